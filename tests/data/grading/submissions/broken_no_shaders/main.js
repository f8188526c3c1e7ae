// Forgot to paste the shaders in.
function main() { var gl = getWebGLContext(canvas); }
