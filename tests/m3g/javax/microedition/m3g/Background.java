package javax.microedition.m3g;

/** The part of M3G 1.1's Background the emitted plans use. */
public class Background {
    private int color = 0;
    private boolean colorClear = true;
    private boolean depthClear = true;

    public void setColor(int ARGB) { color = ARGB; }
    public int getColor() { return color; }
    public void setColorClearEnable(boolean enable) { colorClear = enable; }
    public boolean isColorClearEnabled() { return colorClear; }
    public void setDepthClearEnable(boolean enable) { depthClear = enable; }
    public boolean isDepthClearEnabled() { return depthClear; }
}
