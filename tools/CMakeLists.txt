# Small generators of committed data files (each says in its header what it
# makes and how to run it). Not installed.
add_executable(make_demo_audio make_demo_audio.cpp)
target_link_libraries(make_demo_audio PRIVATE fala_compose fala_phonetics fala_warnings)
