/* A*B + C*D
 * passplan plan for target gles11, rgba8888 framebuffer: 2 passes, 0 copies, 4 texture stages.
 *
 * The caller provides the textures below and draw_quad, which draws one quad covering the
 * width x height viewport at window depth window_z, with texture coordinates (0..1 across
 * the quad) on units 0 .. texture_units-1. When vertex_color is GL_TRUE the quad carries the
 * bound colour input as its vertex colour; when GL_FALSE it must use the current colour
 * (the pass has just set it with glColor4ub), so no colour array may be enabled.
 * draw_quad may change the active texture unit but no other GL state.
 * With GL_FOG on, the quad's vertices lie at the caller's fog coordinate c as their eye
 * distance (eye z = -c), at window depth window_z all the same.
 * Entry state: GL's defaults for what the plan does not set (blend equation FUNC_ADD,
 * texturing off on units the plan does not use). The function leaves the state of its last step.
 */
#include <GLES/gl.h>
#include <GLES/glext.h>

/* Inputs are complete GL_TEXTURE_2D textures (a single-level texture needs a non-mipmap
 * GL_TEXTURE_MIN_FILTER, or its unit does nothing). Temporaries are allocated by the caller,
 * at least width x height, in the format noted; the copies fill them. */
struct passplan_draw_textures {
    GLuint A;
    GLuint B;
    GLuint C;
    GLuint D;
};

typedef void (*passplan_draw_quad_fn)(GLfloat window_z, GLint texture_units, GLboolean vertex_color, void *user_data);

void passplan_draw(const struct passplan_draw_textures *textures, GLsizei width, GLsizei height,
                   passplan_draw_quad_fn draw_quad, void *user_data)
{
    (void)width;
    (void)height;

    /* pass 1 -> framebuffer: A*B fogged */
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, textures->A);
    glEnable(GL_TEXTURE_2D);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_COMBINE);
    glTexEnvi(GL_TEXTURE_ENV, GL_COMBINE_RGB, GL_REPLACE);
    glTexEnvi(GL_TEXTURE_ENV, GL_SRC0_RGB, GL_TEXTURE);
    glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND0_RGB, GL_SRC_COLOR);
    glTexEnvf(GL_TEXTURE_ENV, GL_RGB_SCALE, 1.0f);
    glTexEnvi(GL_TEXTURE_ENV, GL_COMBINE_ALPHA, GL_REPLACE);
    glTexEnvi(GL_TEXTURE_ENV, GL_SRC0_ALPHA, GL_TEXTURE);
    glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND0_ALPHA, GL_SRC_ALPHA);
    glTexEnvf(GL_TEXTURE_ENV, GL_ALPHA_SCALE, 1.0f);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, textures->B);
    glEnable(GL_TEXTURE_2D);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_COMBINE);
    glTexEnvi(GL_TEXTURE_ENV, GL_COMBINE_RGB, GL_MODULATE);
    glTexEnvi(GL_TEXTURE_ENV, GL_SRC0_RGB, GL_TEXTURE);
    glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND0_RGB, GL_SRC_COLOR);
    glTexEnvi(GL_TEXTURE_ENV, GL_SRC1_RGB, GL_PREVIOUS);
    glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND1_RGB, GL_SRC_COLOR);
    glTexEnvf(GL_TEXTURE_ENV, GL_RGB_SCALE, 1.0f);
    glTexEnvi(GL_TEXTURE_ENV, GL_COMBINE_ALPHA, GL_MODULATE);
    glTexEnvi(GL_TEXTURE_ENV, GL_SRC0_ALPHA, GL_TEXTURE);
    glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND0_ALPHA, GL_SRC_ALPHA);
    glTexEnvi(GL_TEXTURE_ENV, GL_SRC1_ALPHA, GL_PREVIOUS);
    glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND1_ALPHA, GL_SRC_ALPHA);
    glTexEnvf(GL_TEXTURE_ENV, GL_ALPHA_SCALE, 1.0f);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_ALPHA_TEST);
    glDisable(GL_STENCIL_TEST);
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_FOG);
    glFogf(GL_FOG_MODE, (GLfloat)GL_LINEAR);
    glFogf(GL_FOG_START, 0.25f);
    glFogf(GL_FOG_END, 0.75f);
    {
        static const GLfloat fog_color[4] = {128 / 255.0f, 140 / 255.0f, 160 / 255.0f, 255 / 255.0f};
        glFogfv(GL_FOG_COLOR, fog_color);
    }
    glDisable(GL_COLOR_LOGIC_OP);
    glDisable(GL_BLEND);
    glDisable(GL_DITHER);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    draw_quad(0.0f, 2, GL_TRUE, user_data);

    /* pass 2 -> framebuffer: A*B + C*D fogged */
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, textures->C);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, textures->D);
    {
        static const GLfloat fog_color[4] = {0 / 255.0f, 0 / 255.0f, 0 / 255.0f, 0 / 255.0f};
        glFogfv(GL_FOG_COLOR, fog_color);
    }
    glEnable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ONE);
    draw_quad(0.0f, 2, GL_TRUE, user_data);
}
