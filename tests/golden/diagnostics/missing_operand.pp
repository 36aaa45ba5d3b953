texture diffuse, lightmap;

// light the base, then add the glow
let lit = diffuse lightmap;
out = lit +
