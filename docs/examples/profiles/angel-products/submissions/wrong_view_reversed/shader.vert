#version 300 es
in vec4 vPosition;
in vec4 vNormal;
out vec3 N, L, E;
uniform mat4 uMV;
uniform mat4 uP;
uniform mat3 uN;
uniform vec4 uLight;

void main()
{
    vec3 pos = (uMV * vPosition).xyz;
    if (uLight.w == 0.0) L = uLight.xyz;
    else L = uLight.xyz - pos;
    E = pos;
    N = uN * vNormal.xyz;
    gl_Position = uP * uMV * vPosition;
}
