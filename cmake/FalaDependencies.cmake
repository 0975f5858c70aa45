# Every third-party dependency, found once. All come from Debian 12 packages
# installed by scripts/install-deps.sh (see DESIGN.md "Dependencies").
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED)                       # SHA-256 of stimuli and protocols
find_package(tomlplusplus REQUIRED)                  # protocols, viseme tables
find_package(nlohmann_json 3 REQUIRED)               # manifests, results.json, landmarks
find_package(CLI11 REQUIRED)                         # the `fala` command line
find_package(glm REQUIRED)                           # vectors, matrices
find_package(TinyGLTF REQUIRED)                      # glTF heads
# OpenImageIO (PNG frames, textures) through pkg-config: Debian's CMake config
# for it references OpenCV include folders that its -dev package does not pull in.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET GLOBAL OpenImageIO)
add_library(OpenImageIO::OpenImageIO ALIAS PkgConfig::OIIO)
find_package(glfw3 3.3 REQUIRED)                     # windows and input
find_package(Eigen3 REQUIRED NO_MODULE)              # statistics
find_package(Boost 1.74 REQUIRED)                    # Boost.Math distributions (header-only)
find_package(NLopt REQUIRED)                         # BOBYQA for the GLMM
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(OPENGL REQUIRED IMPORTED_TARGET opengl)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale libswresample)
pkg_check_modules(OPENAL REQUIRED IMPORTED_TARGET openal)
pkg_check_modules(ESPEAK REQUIRED IMPORTED_TARGET espeak-ng)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(SQLITE REQUIRED IMPORTED_TARGET sqlite3)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot plplot-c++)
if(FALA_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
