# Visemes from measured motion (§III-IV): fiducial tracks in; targets, instants,
# K-means clusters, a viseme model file and the TMJ fit (§V.A) out.
fala_library(fala_derive DEPS fala_visemes fala_phonetics glm::glm
             PRIVATE_DEPS PkgConfig::PLPLOT tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
