fala_test(face DEPS fala_face nlohmann_json::nlohmann_json)
