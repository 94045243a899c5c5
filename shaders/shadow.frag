#version 450
// Shadow views write depth only (shadow.vert).
void main() {
}
