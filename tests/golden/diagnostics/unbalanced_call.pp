let glow = T1.a;
out = lerp(T0, glow,
           0.5 * (T0 + T1);
