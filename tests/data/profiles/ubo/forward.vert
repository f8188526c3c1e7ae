#version 450 core
// An engine's forward pass: per-frame and per-object data in std140 uniform blocks.
layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inNormal;

layout(std140, binding = 0) uniform Frame {
    mat4 viewProjection;
    vec4 eyePosition;        // xyz; w unused
} frame;

layout(std140, binding = 1) uniform Object {
    mat4 model;
    mat4 normalMatrix;       // transpose(inverse(model))
} object;

layout(location = 0) out vec3 vWorldPosition;
layout(location = 1) out vec3 vWorldNormal;

void main() {
    vec4 world = object.model * vec4(inPosition, 1.0);
    vWorldPosition = world.xyz;
    vWorldNormal = mat3(object.normalMatrix) * inNormal;
    gl_Position = frame.viewProjection * world;
}
