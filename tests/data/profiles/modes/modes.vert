// One shader for several exercises: the mode uniforms choose what it draws
attribute vec4 a_Position;
attribute vec4 a_Color;
attribute vec4 a_Normal;
uniform mat4 u_MvpMatrix;
uniform mat4 u_NormalMatrix;
uniform vec3 u_LightColor;
uniform vec3 u_LightDirection;
uniform vec3 u_AmbientLight;
uniform int lightingType;  // 0 flat, 1 Lambert
uniform bool u_lightOn;
varying vec4 v_Color;
void main() {
  gl_Position = u_MvpMatrix * a_Position;
  vec3 normal = normalize(vec3(u_NormalMatrix * a_Normal));
  vec3 color = a_Color.rgb;
  if (lightingType == 1) {
    float nDotL = u_lightOn ? max(dot(u_LightDirection, normal), 0.0) : 0.0;
    color = u_LightColor * a_Color.rgb * nDotL + u_AmbientLight * a_Color.rgb;
  }
  v_Color = vec4(color, a_Color.a);
}
