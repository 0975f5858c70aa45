// GLSL 3.30 core sources of the head shading (docs/render.md "Shading").
#pragma once

namespace fala::render::detail {

inline constexpr const char* kHeadVertexShader = R"glsl(#version 330 core
layout(location = 0) in vec3 aPosition;  // head frame, head units
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;
layout(location = 3) in vec4 aColor;     // linear vertex colour
uniform mat4 uViewProjection;
out vec3 vPosition;
out vec3 vNormal;
out vec2 vUv;
out vec4 vColor;
void main() {
  vPosition = aPosition;
  vNormal = aNormal;
  vUv = aUv;
  vColor = aColor;
  gl_Position = uViewProjection * vec4(aPosition, 1.0);
}
)glsl";

inline constexpr const char* kHeadFragmentShader = R"glsl(#version 330 core
in vec3 vPosition;
in vec3 vNormal;
in vec2 vUv;
in vec4 vColor;
uniform vec3 uEye;
uniform vec4 uBaseColor;      // linear
uniform bool uHasTexture;
uniform sampler2D uTexture;   // sRGB texture: sampled values are linear
uniform float uSpecular;      // highlight strength
uniform float uShininess;     // Blinn-Phong exponent
uniform vec3 uKeyDirection;   // toward the light, unit
uniform vec3 uKeyColor;
uniform vec3 uFillDirection;
uniform vec3 uFillColor;
uniform vec3 uSkyAmbient;
uniform vec3 uGroundAmbient;
out vec4 fragColor;

// IEC 61966-2-1 sRGB transfer function (encoding linear light to 8-bit display values).
vec3 encodeSrgb(vec3 c) {
  vec3 lo = 12.92 * c;
  vec3 hi = 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055;
  return mix(hi, lo, vec3(lessThanEqual(c, vec3(0.0031308))));
}

vec3 blinnPhong(vec3 n, vec3 v, vec3 l, vec3 color, vec3 albedo) {
  float diffuse = max(dot(n, l), 0.0);
  vec3 h = normalize(l + v);
  float highlight = diffuse > 0.0 ? uSpecular * pow(max(dot(n, h), 0.0), uShininess) : 0.0;
  return color * (albedo * diffuse + vec3(highlight));
}

void main() {
  vec3 n = normalize(vNormal);
  vec3 v = normalize(uEye - vPosition);
  if (dot(n, v) < 0.0) n = -n;  // two-sided: back faces light like front faces
  vec4 albedo = vColor * uBaseColor;
  if (uHasTexture) albedo *= texture(uTexture, vUv);
  vec3 ambient = mix(uGroundAmbient, uSkyAmbient, 0.5 + 0.5 * n.y) * albedo.rgb;
  vec3 lit = ambient + blinnPhong(n, v, uKeyDirection, uKeyColor, albedo.rgb) +
             blinnPhong(n, v, uFillDirection, uFillColor, albedo.rgb);
  fragColor = vec4(encodeSrgb(clamp(lit, 0.0, 1.0)), 1.0);
}
)glsl";

}  // namespace fala::render::detail
