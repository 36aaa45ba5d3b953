/* stencilled decal(A), then B blended, then luminance + K
 * passplan plan for target gl13, rgb565 framebuffer: 3 passes, 1 copy, 4 texture stages.
 *
 * The caller provides the textures below and draw_quad, which draws one quad covering the
 * width x height viewport at window depth window_z, with texture coordinates (0..1 across
 * the quad) on units 0 .. texture_units-1. When vertex_color is GL_TRUE the quad carries the
 * bound colour input as its vertex colour; when GL_FALSE it must use the current colour
 * (the pass has just set it with glColor4ub), so no colour array may be enabled.
 * draw_quad may change the active texture unit but no other GL state.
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
    GLuint T0; /* temporary, GL_LUMINANCE */
    GLuint no_texture; /* any complete texture: bound to units that combine without reading one */
};

typedef void (*passplan_draw_quad_fn)(GLfloat window_z, GLint texture_units, GLboolean vertex_color, void *user_data);

void passplan_draw(const struct passplan_draw_textures *textures, GLsizei width, GLsizei height,
                   passplan_draw_quad_fn draw_quad, void *user_data)
{
    /* clear */
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_DITHER);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glClearColor(0 / 255.0f, 0 / 255.0f, 0 / 255.0f, 0 / 255.0f);
    glDepthMask(GL_TRUE);
    glClearDepthf(1.0f);
    glStencilMask(0xffffffffu);
    glClearStencil(0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);

    /* pass 1 -> framebuffer: decal(A) over color */
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, textures->A);
    glEnable(GL_TEXTURE_2D);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_DECAL);
    glActiveTexture(GL_TEXTURE1);
    glDisable(GL_TEXTURE_2D);
    glEnable(GL_SCISSOR_TEST);
    glScissor(8, 8, 240, 240);
    glEnable(GL_ALPHA_TEST);
    glAlphaFunc(GL_GEQUAL, 128 / 255.0f);
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_ALWAYS, 1, 0xffffffffu);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDisable(GL_COLOR_LOGIC_OP);
    glDisable(GL_BLEND);
    glEnable(GL_DITHER);
    draw_quad(0.5f, 1, GL_TRUE, user_data);

    /* pass 2 -> framebuffer: blend(B, K) xor previous */
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, textures->B);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_BLEND);
    {
        static const GLfloat constant[4] = {255 / 255.0f, 128 / 255.0f, 0 / 255.0f, 255 / 255.0f};
        glTexEnvfv(GL_TEXTURE_ENV, GL_TEXTURE_ENV_COLOR, constant);
    }
    glColor4ub(255, 255, 255, 255);
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_ALPHA_TEST);
    glStencilFunc(GL_EQUAL, 1, 0xffu);
    glStencilOp(GL_KEEP, GL_INCR_WRAP_OES, GL_KEEP);
    glStencilMask(0x0u);
    glDepthMask(GL_FALSE);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(-1.0f, -2.0f);
    glEnable(GL_COLOR_LOGIC_OP);
    glLogicOp(GL_XOR);
    glEnable(GL_BLEND);
    glBlendFunc(GL_DST_COLOR, GL_ZERO);
    glDisable(GL_DITHER);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_FALSE);
    draw_quad(0.5f, 1, GL_FALSE, user_data);

    /* copy 1 -> T0 (GL_LUMINANCE): luminance of the framebuffer */
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, textures->T0);
    glCopyTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, 0, 0, width, height);

    /* pass 3 -> framebuffer: T0 + K */
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_REPLACE);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, textures->no_texture);
    glEnable(GL_TEXTURE_2D);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_COMBINE);
    glTexEnvi(GL_TEXTURE_ENV, GL_COMBINE_RGB, GL_ADD);
    glTexEnvi(GL_TEXTURE_ENV, GL_SRC0_RGB, GL_PREVIOUS);
    glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND0_RGB, GL_SRC_COLOR);
    glTexEnvi(GL_TEXTURE_ENV, GL_SRC1_RGB, GL_CONSTANT);
    glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND1_RGB, GL_SRC_COLOR);
    glTexEnvf(GL_TEXTURE_ENV, GL_RGB_SCALE, 1.0f);
    glTexEnvi(GL_TEXTURE_ENV, GL_COMBINE_ALPHA, GL_REPLACE);
    glTexEnvi(GL_TEXTURE_ENV, GL_SRC0_ALPHA, GL_PREVIOUS);
    glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND0_ALPHA, GL_SRC_ALPHA);
    glTexEnvf(GL_TEXTURE_ENV, GL_ALPHA_SCALE, 1.0f);
    {
        static const GLfloat constant[4] = {16 / 255.0f, 16 / 255.0f, 16 / 255.0f, 0 / 255.0f};
        glTexEnvfv(GL_TEXTURE_ENV, GL_TEXTURE_ENV_COLOR, constant);
    }
    glDisable(GL_STENCIL_TEST);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_COLOR_LOGIC_OP);
    glDisable(GL_BLEND);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    draw_quad(0.0f, 2, GL_TRUE, user_data);
}
