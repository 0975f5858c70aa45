fala_test(phonetics DEPS fala_phonetics)
