# Phone inventory (IPA + aliases) and readers/writers of timed transcriptions.
fala_library(fala_phonetics DEPS fala_core)
