# The libFuzzer targets are built with clang from tests/phonetics/CMakeLists.txt
# (the main build uses g++, which has no libFuzzer); this folder holds their
# sources and the script that runs them. Nothing more to do here.
