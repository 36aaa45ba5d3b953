texture detail;
(detail + lightmap) * 0.5
