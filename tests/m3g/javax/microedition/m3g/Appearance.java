package javax.microedition.m3g;

/** The part of M3G 1.1's Appearance the emitted plans use (here with up to 8 texture units). */
public class Appearance {
    private final Texture2D[] textures = new Texture2D[8];
    private CompositingMode compositingMode;
    private Fog fog;

    public void setTexture(int index, Texture2D texture) {
        if (index < 0 || index >= textures.length) throw new IndexOutOfBoundsException("index");
        textures[index] = texture;
    }
    public Texture2D getTexture(int index) { return textures[index]; }
    public void setCompositingMode(CompositingMode mode) { compositingMode = mode; }
    public CompositingMode getCompositingMode() { return compositingMode; }
    public void setFog(Fog fog) { this.fog = fog; }
    public Fog getFog() { return fog; }
}
