fala_test(e2e DEPS fala_core nlohmann_json::nlohmann_json)
if(TARGET e2e_tests)
  add_dependencies(e2e_tests fala)
endif()
