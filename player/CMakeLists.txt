# The talking head, as a pipeline of one library per folder:
#   phonetics -> visemes -> motion -> face -> render -> compose ; media (audio/video files, audio clock)
add_subdirectory(phonetics)
add_subdirectory(visemes)
add_subdirectory(motion)
add_subdirectory(face)
add_subdirectory(render)
add_subdirectory(media)
add_subdirectory(compose)
add_subdirectory(derive)

add_library(fala_player INTERFACE)
target_link_libraries(fala_player INTERFACE fala_phonetics fala_visemes fala_motion fala_face fala_render fala_media fala_compose)
add_library(fala::player ALIAS fala_player)
