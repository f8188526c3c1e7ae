#version 300 es
precision highp float;
in vec3 N, L, E;
out vec4 fColor;
uniform vec4 uKaLa, uKdLd, uKsLs;
uniform float uAlpha;

void main()
{
    vec3 n = normalize(N);
    vec3 l = normalize(L);
    vec3 e = normalize(E);
    vec3 h = normalize(l + e);
    vec4 ambient = uKaLa;
    float kd = max(dot(l, n), 0.0);
    vec4 diffuse = kd * uKdLd;
    float ks = pow(max(dot(n, h), 0.0), uAlpha);
    vec4 specular = ks * uKsLs;
    if (dot(l, n) < 0.0) specular = vec4(0.0, 0.0, 0.0, 1.0);
    fColor = ambient + diffuse + specular;
    fColor.a = 1.0;
}
