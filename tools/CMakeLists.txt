# Small generators of committed data files (each says in its header what it
# makes and how to run it). Not installed.
add_executable(make_demo_audio make_demo_audio.cpp)
target_link_libraries(make_demo_audio PRIVATE fala_compose fala_phonetics fala_warnings)
add_executable(make_readme_frames make_readme_frames.cpp)
target_link_libraries(make_readme_frames PRIVATE fala_compose fala_visemes fala_phonetics fala_warnings)
add_executable(make_viseme_atlas make_viseme_atlas.cpp)
target_link_libraries(make_viseme_atlas PRIVATE fala_compose fala_visemes fala_warnings)
