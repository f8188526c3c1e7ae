#version 450 core
layout(location = 0) in vec3 vWorldPosition;
layout(location = 1) in vec3 vWorldNormal;
layout(location = 0) out vec4 outColor;

const int MAX_LIGHTS = 4;

struct LightData {
    vec4 position;           // w = 1: a point light at xyz; w = 0: the direction toward it
    vec4 ambient;
    vec4 diffuse;
    vec4 specular;
};

layout(std140, binding = 0) uniform Frame {
    mat4 viewProjection;
    vec4 eyePosition;
} frame;

layout(std140, binding = 2) uniform Lighting {
    vec4 globalAmbient;
    LightData lights[MAX_LIGHTS];
    int lightCount;
} lighting;

layout(std140, binding = 3) uniform MaterialData {
    vec4 ka;
    vec4 kd;
    vec4 ks;
    float shininess;
} material;

void main() {
    vec3 n = normalize(vWorldNormal);
    vec3 v = normalize(frame.eyePosition.xyz - vWorldPosition);
    vec3 color = material.ka.rgb * lighting.globalAmbient.rgb;
    for (int i = 0; i < lighting.lightCount; ++i) {
        LightData light = lighting.lights[i];
        vec3 l = light.position.w == 0.0 ? normalize(light.position.xyz)
                                         : normalize(light.position.xyz - vWorldPosition);
        float nl = dot(n, l);
        color += material.ka.rgb * light.ambient.rgb;
        color += material.kd.rgb * light.diffuse.rgb * max(nl, 0.0);
        if (nl > 0.0) {
            vec3 r = reflect(-l, n);
            color += material.ks.rgb * light.specular.rgb * pow(max(dot(r, v), 0.0), material.shininess);
        }
    }
    outColor = vec4(color, 1.0);
}
