# Context-dependent visemes (paper §IV, Tables I-II): data tables and phone->viseme rules.
fala_library(fala_visemes DEPS fala_phonetics glm::glm PRIVATE_DEPS tomlplusplus::tomlplusplus)
