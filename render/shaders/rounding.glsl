// herd_r8: a value in [0, 1] rounded as an 8-bit unorm target stores it, so a mask combined in
// one pass equals the same mask written to a target by another and read back. Included before a
// stage's main().
float herd_r8(float v) { return roundEven(clamp(v, 0.0, 1.0) * 255.0) / 255.0; }
