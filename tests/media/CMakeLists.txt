fala_test(media DEPS fala_media)
