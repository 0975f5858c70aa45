fala_test(face DEPS fala_face)
