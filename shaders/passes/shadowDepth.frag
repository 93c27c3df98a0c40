#version 300 es
// Depth only (shadowDepth.vert); WebGL2 needs a fragment shader.
precision highp float;
void main() {}
