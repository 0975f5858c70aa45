fala_test(render DEPS fala_render)
