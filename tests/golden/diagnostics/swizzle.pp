texture diffuse;
diffuse.xyz
