# Face rig: glTF heads, landmarks, TMJ jaw (eq. 2-4) and lip (eq. 5-8) deformation, the default head.
fala_library(fala_face DEPS fala_motion glm::glm PRIVATE_DEPS TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json OpenImageIO::OpenImageIO)
