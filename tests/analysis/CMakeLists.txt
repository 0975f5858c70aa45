fala_test(analysis DEPS fala_analysis nlohmann_json::nlohmann_json PkgConfig::SQLITE OpenImageIO::OpenImageIO)
