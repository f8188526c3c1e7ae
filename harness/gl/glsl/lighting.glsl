// The illumination equation of MODEL.md, shared by golden.vert and golden.frag (spliced in where
// they say #include_lighting). Every term and light kind the case does not call for is compiled
// out, as in the reference's kernel.
// Uniforms are shared by both stages, so their precision must agree: highp on GLES (the vertex
// stage's), nothing on desktop GLSL 1.10, which has no precision qualifiers.
#ifdef GL_ES
#define SHADECHECK_HIGHP highp
#else
#define SHADECHECK_HIGHP
#endif
uniform SHADECHECK_HIGHP vec3 u_EyePosition;
#ifdef VIEWER_INFINITE
uniform SHADECHECK_HIGHP vec3 u_ViewDirection;
#endif
uniform SHADECHECK_HIGHP vec3 u_Ka;
uniform SHADECHECK_HIGHP vec3 u_Kd;
uniform SHADECHECK_HIGHP vec3 u_Ks;
uniform SHADECHECK_HIGHP float u_Shininess;
uniform SHADECHECK_HIGHP float u_Alpha;
uniform SHADECHECK_HIGHP vec3 u_GlobalAmbient;
uniform SHADECHECK_HIGHP vec3 u_Attenuation;
#if NUM_LIGHTS > 0
uniform SHADECHECK_HIGHP vec4 u_LightPosition[NUM_LIGHTS];  // w = 1: point light at xyz; w = 0: unit direction toward it
uniform SHADECHECK_HIGHP vec3 u_LightAmbient[NUM_LIGHTS];
uniform SHADECHECK_HIGHP vec3 u_LightDiffuse[NUM_LIGHTS];
uniform SHADECHECK_HIGHP vec3 u_LightSpecular[NUM_LIGHTS];
#ifdef PER_LIGHT_ATTENUATION
uniform SHADECHECK_HIGHP vec3 u_LightAttenuation[NUM_LIGHTS];  // (a, b, c) of each light
#endif
#endif

vec3 illuminate(vec3 p, vec3 n_raw, vec3 base) {
#ifdef VERTEX_COLOR
  vec3 ka = base;
  vec3 kd = base;
#else
  vec3 ka = u_Ka;
  vec3 kd = u_Kd;
#endif
  vec3 n = normalize(n_raw);
  vec3 ambient = vec3(0.0);
  vec3 diffuse = vec3(0.0);
  vec3 specular = vec3(0.0);
#ifdef SPECULAR
#ifdef VIEWER_INFINITE
  vec3 v = u_ViewDirection;
#else
  vec3 v = normalize(u_EyePosition - p);
#endif
#endif
#ifdef GLOBAL_AMBIENT
  ambient = ka * u_GlobalAmbient;
#endif
#if NUM_LIGHTS > 0
  for (int i = 0; i < NUM_LIGHTS; ++i) {
#ifdef AMBIENT
    ambient += ka * u_LightAmbient[i];
#endif
#if defined(DIFFUSE) || defined(SPECULAR)
    vec3 l = u_LightPosition[i].xyz;
    float f = 1.0;
#if defined(HAS_POINT)
#if defined(HAS_DIRECTIONAL)
    if (u_LightPosition[i].w != 0.0) {
#endif
      vec3 toLight = u_LightPosition[i].xyz - p;
      l = normalize(toLight);
#ifdef ATTENUATION
      float d = length(toLight);
#ifdef PER_LIGHT_ATTENUATION
      vec3 att = u_LightAttenuation[i];
      f = 1.0 / (att.x + att.y * d + att.z * d * d);
#else
      f = 1.0 / (u_Attenuation.x + u_Attenuation.y * d + u_Attenuation.z * d * d);
#endif
#endif
#if defined(HAS_DIRECTIONAL)
    }
#endif
#endif
    float nDotL = dot(l, n);
#ifdef DIFFUSE
    diffuse += kd * u_LightDiffuse[i] * (max(nDotL, 0.0) * f);
#endif
#ifdef SPECULAR
#ifdef SPECULAR_UNGATED
    if (true) {  // the case declares the specular term ungated (specular_gate = "none")
#else
    if (nDotL > 0.0) {
#endif
#ifdef BLINN
      float base_s = max(dot(n, normalize(l + v)), 0.0);
#else
      float base_s = max(dot(reflect(-l, n), v), 0.0);
#endif
      specular += u_Ks * u_LightSpecular[i] * (pow(base_s, u_Shininess) * f);
    }
#endif
#endif
  }
#endif
  return ambient + diffuse + specular;
}
