# The `fala` binary: a thin front end. Each subcommand lives in commands/<name>.cpp
# and registers itself (commands/registry.h); main.cpp parses and maps errors to exit codes.
file(GLOB _cmd CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_executable(fala main.cpp ${_cmd})
target_include_directories(fala PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fala PRIVATE fala_core fala_player fala_plots fala_stimuli fala_recordings fala_experiment fala_session_window fala_analysis fala_derive
                                   CLI11::CLI11 nlohmann_json::nlohmann_json fala_warnings)
install(TARGETS fala RUNTIME DESTINATION bin)
