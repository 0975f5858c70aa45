// tinygltf (and the stb_image it decodes embedded images with) compiled into
// the glTF and landmarks fuzzers, so that they run instrumented like fala's
// own code; the main build links Debian's prebuilt libtinygltf instead.
#define TINYGLTF_IMPLEMENTATION
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <tiny_gltf.h>
