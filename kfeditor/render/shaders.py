"""GLSL 3.30 core sources.  Conventions shared by all programs:

``u_proj``      world (relative to the cache origin) -> clip, row-major mat4.
``u_viewport``  framebuffer size in pixels; pixel offsets become clip offsets
                as ``off * 2 / u_viewport`` (this is what keeps line widths and
                markers a constant size in pixels at any zoom).
"""

# Grid lines without any vertex buffer: instance i is the 1-pixel-wide line
# at u_first + i * u_spacing (framebuffer pixels) across the whole viewport,
# so panning and zooming only change uniforms.
GRIDLINE_VS = """
#version 330 core
uniform vec2 u_viewport;
uniform int u_axis;           // 0: vertical lines (constant x), 1: horizontal lines
uniform float u_first;        // pixel position of instance 0
uniform float u_spacing;      // pixels between lines
uniform int u_first_index;    // index of instance 0 in the major cycle
uniform int u_every;          // a major line every u_every lines
uniform vec2 u_span;          // extent along the line, pixels (from, to)
uniform float u_width;        // whole pixels across (the content scale, rounded)
flat out int v_major;
void main() {
    vec2 c = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1));
    float pos = u_first + float(gl_InstanceID) * u_spacing;
    float across = pos - 0.5 + c.x * u_width;
    float along = mix(u_span.x, u_span.y, c.y);
    vec2 p = (u_axis == 0) ? vec2(across, along) : vec2(along, across);
    gl_Position = vec4(p / u_viewport * 2.0 - 1.0, 0.0, 1.0);
    v_major = int((u_first_index + gl_InstanceID) % u_every == 0);
}
"""

GRIDLINE_FS = """
#version 330 core
uniform vec4 u_minor_color;
uniform vec4 u_major_color;
flat in int v_major;
out vec4 frag;
void main() { frag = (v_major == 1) ? u_major_color : u_minor_color; }
"""

# A filled rectangle in framebuffer pixels (the speed window's [0,1]x[0,1] area).
RECT_FS = """
#version 330 core
uniform vec4 u_color;
out vec4 frag;
void main() { frag = u_color; }
"""

STROKE_VS = """
#version 330 core
layout(location = 0) in vec2 a_world;
layout(location = 1) in vec2 a_off;
layout(location = 2) in float a_edge;
uniform mat4 u_proj;
uniform vec2 u_viewport;
out float v_edge;
void main() {
    vec4 c = u_proj * vec4(a_world, 0.0, 1.0);
    c.xy += a_off * 2.0 / u_viewport;
    gl_Position = c;
    v_edge = a_edge;
}
"""

STROKE_FS = """
#version 330 core
uniform vec4 u_color;
uniform float u_half_width;   // true half width in pixels
uniform float u_feather;      // extra pixels on each side of the geometry
in float v_edge;
out vec4 frag;
void main() {
    float d = abs(v_edge) * (u_half_width + u_feather);
    float a = clamp(u_half_width + 0.5 - d, 0.0, 1.0);
    frag = vec4(u_color.rgb, u_color.a * a);
}
"""

# Squares and circles of a constant pixel size, one instance per point.
MARKER_VS = """
#version 330 core
layout(location = 3) in vec2 a_center;
uniform mat4 u_proj;
uniform vec2 u_viewport;
uniform float u_size;         // outer size in pixels
out vec2 v_local;             // pixels from the centre
void main() {
    vec2 corner = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1)) * 2.0 - 1.0;
    float h = u_size * 0.5 + 1.0;
    vec4 c = u_proj * vec4(a_center, 0.0, 1.0);
    c.xy += corner * h * 2.0 / u_viewport;
    gl_Position = c;
    v_local = corner * h;
}
"""



def marker_fs(uniforms: str, distance: str) -> str:
    """Source of an antialiased marker fragment shader: ``uniforms`` declares
    the size and shape uniforms, ``distance`` (statements in ``main``) sets
    ``float d``, the signed pixel distance from ``v_local`` to the outline
    (negative inside); the fill, the ``u_border_px`` border and the coverage
    are shared.  Serves :data:`MARKER_FS` and
    :data:`kfeditor.render.timing_gl.MARK_FS`."""
    return ("\n#version 330 core\n" + uniforms
            + "uniform vec4 u_fill;\nuniform vec4 u_border;\nuniform float u_border_px;\n"
            "in vec2 v_local;\nout vec4 frag;\nvoid main() {\n" + distance
            + "    float outer = clamp(0.5 - d, 0.0, 1.0);\n"
            "    float inner = clamp(0.5 - (d + u_border_px), 0.0, 1.0);\n"
            "    vec4 c = mix(u_border, u_fill, inner);\n"
            "    frag = vec4(c.rgb, c.a * outer);\n}\n")


MARKER_FS = marker_fs("""uniform float u_size;
uniform int u_shape;          // 0 square, 1 circle
""", """    float h = u_size * 0.5;
    float d = (u_shape == 0) ? max(abs(v_local.x), abs(v_local.y)) - h : length(v_local) - h;
""")

# The teapot mesh (view space, width 1) scaled to pixels, one instance per keyframe.
TEAPOT_VS = """
#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
layout(location = 3) in vec2 a_center;
uniform mat4 u_proj;
uniform vec2 u_viewport;
uniform float u_size;         // width in pixels
uniform mat2 u_rot;           // in-plane rotation (and mirror) of the marker
uniform float u_z0;           // depth of instance 0
uniform float u_zstep;        // depth step per instance (later instances on top)
uniform float u_zscale;       // depth extent of one teapot
out vec3 v_nrm;
void main() {
    vec4 c = u_proj * vec4(a_center, 0.0, 1.0);
    vec2 p = u_rot * a_pos.xy * u_size;
    float z = u_z0 - float(gl_InstanceID) * u_zstep - a_pos.z * u_zscale;
    gl_Position = vec4(c.xy + p * 2.0 / u_viewport, z, 1.0);
    v_nrm = vec3(u_rot * a_nrm.xy, a_nrm.z);
}
"""

TEAPOT_FS = """
#version 330 core
uniform vec3 u_color;
uniform vec3 u_light;         // unit vector towards the light, view space
uniform float u_ambient;
uniform float u_specular;
in vec3 v_nrm;
out vec4 frag;
void main() {
    vec3 n = normalize(v_nrm);
    if (n.z < 0.0) n = -n;    // the model mixes orientations; light the side we see
    float lambert = max(dot(n, u_light), 0.0);
    vec3 h = normalize(u_light + vec3(0.0, 0.0, 1.0));
    float spec = pow(max(dot(n, h), 0.0), 48.0) * u_specular;
    vec3 c = u_color * (u_ambient + (1.0 - u_ambient) * lambert) + vec3(spec);
    frag = vec4(min(c, vec3(1.0)), 1.0);
}
"""

# Keyframe teapots: one pre-shaded sprite of the teapot mesh (rendered once
# from the tessellated model, premultiplied alpha) per instance, its quad
# snapped to whole pixels so texels map 1:1 to pixels (as sharp as the mesh).
SPRITE_VS = """
#version 330 core
layout(location = 3) in vec2 a_center;
uniform mat4 u_proj;
uniform vec2 u_viewport;
uniform vec2 u_sprite;        // sprite size in pixels (integers)
out vec2 v_uv;
void main() {
    vec2 corner = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1));
    vec4 c = u_proj * vec4(a_center, 0.0, 1.0);
    vec2 px = (c.xy * 0.5 + 0.5) * u_viewport;
    vec2 ll = floor(px - u_sprite * 0.5 + 0.5);
    vec2 p = ll + corner * u_sprite;
    gl_Position = vec4(p / u_viewport * 2.0 - 1.0, 0.0, 1.0);
    v_uv = corner;
}
"""

SPRITE_FS = """
#version 330 core
uniform sampler2D u_tex;
in vec2 v_uv;
out vec4 frag;
void main() {
    vec4 c = texture(u_tex, v_uv);
    if (c.a == 0.0) discard;
    frag = c;
}
"""

# A textured rectangle given in framebuffer pixels (the blue teapot image).
QUAD_VS = """
#version 330 core
uniform vec4 u_rect;          // x0, y0, x1, y1 in framebuffer pixels
uniform vec2 u_viewport;
out vec2 v_uv;
void main() {
    vec2 c = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1));
    vec2 p = mix(u_rect.xy, u_rect.zw, c);
    gl_Position = vec4(p / u_viewport * 2.0 - 1.0, 0.0, 1.0);
    v_uv = c;
}
"""
