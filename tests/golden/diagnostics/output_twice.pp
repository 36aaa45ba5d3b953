texture diffuse;
out.rgb = diffuse.rgb;
out.a = diffuse.a;
out.rgb = 0.5 diffuse;
