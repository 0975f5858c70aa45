# The study database below experiment (which writes it) and analysis (which
# reads it): the schema and its version, written once, and one SQLite wrapper.
fala_library(fala_study DEPS fala_core PkgConfig::SQLITE)
