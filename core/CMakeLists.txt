# fala_core: errors with input context and exit codes, atomic file output, text
# utilities, the strict TOML reader, data-file lookup, hashing, version.
# Everything else depends on it.
fala_library(fala_core DEPS tomlplusplus::tomlplusplus PRIVATE_DEPS OpenSSL::Crypto)
target_include_directories(fala_core PUBLIC ${CMAKE_BINARY_DIR}/generated)
add_dependencies(fala_core fala_version_header)
target_compile_definitions(fala_core PRIVATE FALA_SOURCE_DATA_DIR="${FALA_SOURCE_DATA_DIR}"
                                             FALA_INSTALL_DATA_DIR="${CMAKE_INSTALL_PREFIX}/share/fala")
