"""The teapot data and its tessellation (no GL)."""
import numpy as np
import pytest

from kfeditor.render.teapot import load_teapot, marker_mesh, tessellate
from tests.tolerances import COORD_ROUND_OFF


def test_counts_and_indices():
    v, p = load_teapot()
    assert v.shape == (306, 3) and p.shape == (32, 16)
    assert p.min() >= 0 and p.max() < 306
    assert np.isfinite(v).all()


def test_shape_of_the_model():
    v, _ = load_teapot()
    # Stands on z = 0, lid knob at 3.15, spout tip at x = 3.525, handle back at x = -3.
    assert v[:, 2].min() == 0.0 and v[:, 2].max() == 3.15
    assert v[:, 0].max() == 3.525 and v[:, 0].min() == -3.0
    # Mirror-symmetric about the y = 0 plane: every vertex has its mirror image
    # (a typo in the table would almost surely break this).
    s = {tuple(np.round(x, 6)) for x in v}
    assert all((x[0], -x[1], x[2]) in s for x in np.round(v, 6))


def test_patches_share_edges():
    # The 4 rim patches form a closed ring: each one's last column is the next one's first.
    _, p = load_teapot()
    ring = p[:4].reshape(4, 4, 4)
    for a in range(4):
        assert (ring[a][:, 3] == ring[(a + 1) % 4][:, 0]).all()


def test_tessellation_normals_finite_and_unit():
    v, p = load_teapot()
    pos, nrm, tris = tessellate(v, p, 6)
    assert pos.shape == (32 * 49, 3) and nrm.shape == pos.shape
    assert np.isfinite(nrm).all()
    assert np.allclose(np.linalg.norm(nrm, axis=1), 1.0, atol=COORD_ROUND_OFF)
    assert tris.max() < len(pos)


@pytest.mark.parametrize("pole", [(0.0, 0.0, 3.15), (0.0, 0.0, 0.0)])
def test_degenerate_poles_get_vertical_normals(pole):
    # The lid knob and the bottom centre collapse a whole patch edge to a point.
    v, p = load_teapot()
    pos, nrm, _ = tessellate(v, p, 8)
    at = np.linalg.norm(pos - np.array(pole), axis=1) < COORD_ROUND_OFF
    assert at.sum() >= 4
    assert (np.abs(nrm[at, 2]) > 0.99).all()


def test_no_zero_area_triangles():
    v, p = load_teapot()
    pos, _, tris = tessellate(v, p, 5)
    e1, e2 = pos[tris[:, 1]] - pos[tris[:, 0]], pos[tris[:, 2]] - pos[tris[:, 0]]
    assert (np.linalg.norm(np.cross(e1, e2), axis=1) > 1e-12).all()


def test_marker_mesh_is_unit_width_and_centred():
    pos, nrm, tris = marker_mesh(4, 22.0, -18.0)
    assert pos.dtype == np.float32 and tris.dtype == np.uint32
    assert np.isclose(pos[:, 0].max() - pos[:, 0].min(), 1.0, atol=1e-6)
    assert np.isclose(pos[:, 0].max() + pos[:, 0].min(), 0.0, atol=1e-6)
    assert np.isclose(pos[:, 1].max() + pos[:, 1].min(), 0.0, atol=1e-6)
    # Seen from the side: wider than tall.
    assert 0.35 < pos[:, 1].max() - pos[:, 1].min() < 0.75


def test_bad_file_is_refused(tmp_path):
    f = tmp_path / "t.txt"
    f.write_text("vertices 2\n0 0 0\n1 1\npatches 0\n")
    with pytest.raises(ValueError, match="t.txt:3"):
        load_teapot(f)
