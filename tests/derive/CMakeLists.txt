fala_test(derive DEPS fala_derive fala_visemes nlohmann_json::nlohmann_json)
if(TARGET derive_tests)
  target_sources(derive_tests PRIVATE synthetic_tracks.cpp)
endif()
