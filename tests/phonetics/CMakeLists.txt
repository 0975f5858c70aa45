fala_test(phonetics DEPS fala_phonetics)
# The TextGrid, .lab and phone-duration fuzzers are in fuzz/CMakeLists.txt.
