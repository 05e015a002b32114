"""The thin layer between the viewer and meshcat 0.3.2, with its known quirks handled.

Quirks of meshcat 0.3.2 and how this module avoids them:

- ``meshcat.transformations`` calls ``numpy.array(..., copy=False)``, which fails on numpy 2
  when given a list. Nothing here uses it: transforms are built as float ndarrays here.
- ``Visualizer.close()`` is broken and ``Visualizer.static_html()`` needs a running server.
  The static page is written here, in-process, from the same packed commands the live server
  receives, so no server process is needed for ``--html``; the live server is our own
  loopback-only process (:mod:`aeroshell.viewer.server`), stopped by its process id.
- ``import meshcat`` pulls in ``meshcat.servers.zmqserver`` only through ``Visualizer``; the
  ``zmq.eventloop`` deprecation warning it raises is kept out of this process (only
  ``meshcat.geometry`` and ``meshcat.commands`` are imported here).
- ``Visualizer.wait()`` blocks until a browser connects; it is never used.
- Per-face colours need duplicated vertices (three.js colours vertices): see
  :func:`face_coloured_geometry`.
- Line widths are always one pixel in WebGL, so vectors and trim lines are drawn as tubes.
- The default camera's far plane is 100 m; scenes set their own camera (far plane 5 km).
"""

from __future__ import annotations

import base64
import io
import uuid
import warnings

import numpy as np

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    import umsgpack
    from meshcat import geometry as mg
    from meshcat.commands import SetObject, SetProperty, SetTransform

__all__ = [
    "Command",
    "TexturedQuad",
    "face_coloured_geometry",
    "image_texture",
    "mesh_object",
    "pack",
    "set_object",
    "set_property",
    "set_transform",
    "static_page",
    "viewer_js",
]

#: A lowered meshcat command: the dict the viewer decodes from msgpack.
Command = dict


def pack(command: Command) -> bytes:
    """Return the msgpack bytes the meshcat viewer decodes for ``command``."""
    return umsgpack.packb(command)


def _path(path: str):
    from meshcat.path import Path

    parts = tuple(p for p in path.split("/") if p)
    return Path(parts)


def set_object(path: str, obj) -> Command:
    """Lowered ``set_object`` command for a meshcat object (or camera) at ``path``."""
    return SetObject(obj, path=_path(path)).lower()


def set_property(path: str, key: str, value) -> Command:
    """Lowered ``set_property`` command."""
    return SetProperty(key, value, _path(path)).lower()


def set_transform(path: str, matrix: np.ndarray) -> Command:
    """Lowered ``set_transform`` command for a 4 x 4 homogeneous matrix (ndarray)."""
    m = np.asarray(matrix, dtype=float).reshape(4, 4)
    return SetTransform(m, _path(path)).lower()


def face_coloured_geometry(vertices: np.ndarray, faces: np.ndarray,
                           face_rgb: np.ndarray) -> mg.TriangularMeshGeometry:
    """Flat-shaded geometry with one colour per face.

    Each face gets its own three vertices, so that the per-vertex colour attribute of
    three.js gives uniform, unblended face colours.

    Parameters
    ----------
    vertices : (n, 3) float array, m
    faces : (m, 3) int array
    face_rgb : (m, 3) float array in [0, 1]
    """
    faces = np.asarray(faces, dtype=np.int64)
    v = np.asarray(vertices, dtype=np.float32)[faces].reshape(-1, 3)
    c = np.repeat(np.asarray(face_rgb, dtype=np.float32), 3, axis=0)
    f = np.arange(v.shape[0], dtype=np.uint32).reshape(-1, 3)
    return mg.TriangularMeshGeometry(v, f, color=c)


def mesh_object(geometry, *, color: int = 0xFFFFFF, vertex_colors: bool = False,
                lit: bool = False, opacity: float = 1.0, on_top: bool = False, texture=None,
                front_only: bool = False):
    """A meshcat ``Mesh`` object.

    Parameters
    ----------
    lit
        Lambert (shaded by the scene lights) when True, unlit (exact colours) when False.
    on_top
        Drawn after the opaque objects and without depth test, so that it stays visible
        inside a closed vehicle (trim lines, CG, moment point).
    front_only
        Draw only the outward side of each face (a closed body with outward normals): the
        inner side of a thin shell then never shows through its outer side.
    """
    kwargs = {}
    if on_top:
        kwargs["depthTest"] = False
        kwargs["depthWrite"] = False
    material_cls = mg.MeshLambertMaterial if lit else mg.MeshBasicMaterial
    material = material_cls(
        color=color, vertexColors=vertex_colors, opacity=opacity,
        transparent=True if (on_top or texture is not None or opacity < 1.0) else False,
        map=texture, side=0 if front_only else 2, **kwargs,
    )
    return mg.Mesh(geometry, material)


class TexturedQuad(mg.Geometry):
    """A flat rectangle with texture coordinates, in the body x-z plane facing -y.

    Parameters
    ----------
    width, height : float
        Size in metres along x and z.
    """

    def __init__(self, width: float, height: float):
        super().__init__()
        self.width = float(width)
        self.height = float(height)

    def lower(self, object_data):
        w, h = self.width / 2.0, self.height / 2.0
        pos = np.array([[-w, 0, -h], [w, 0, -h], [w, 0, h], [-w, 0, h]], dtype=np.float32)
        uv = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=np.float32)
        index = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.uint32)
        return {
            "uuid": self.uuid,
            "type": "BufferGeometry",
            "data": {
                "attributes": {
                    "position": mg.pack_numpy_array(pos.T),
                    "uv": mg.pack_numpy_array(uv.T),
                },
                "index": mg.pack_numpy_array(index.T),
            },
        }


def image_texture(png: bytes):
    """A meshcat texture from PNG bytes (embedded as a data URL)."""
    return mg.ImageTexture(mg.PngImage(png))


def perspective_camera(fov_deg: float = 40.0, aspect: float = 1.5, near: float = 0.05,
                       far: float = 5000.0):
    """A perspective camera (vertical field of view in deg, near and far planes in m)."""
    return mg.PerspectiveCamera(fov=fov_deg, aspect=aspect, near=near, far=far)


def viewer_js() -> str:
    """The meshcat viewer's JavaScript bundle (three.js included), read from the wheel."""
    from importlib import resources

    ref = resources.files("meshcat") / "viewer" / "dist" / "main.min.js"
    return ref.read_text(encoding="utf-8")


def static_page(commands: list[Command], *, title: str = "aeroshell", overlay_html: str = "",
                ) -> str:
    """One self-contained HTML page that replays ``commands`` into the meshcat viewer.

    The viewer bundle and the scene (msgpack, base64) are inlined: the page opens offline.
    """
    blobs = ",\n".join(
        '"' + base64.b64encode(pack(c)).decode("ascii") + '"' for c in commands
    )
    js = viewer_js().replace("</script", "<\\/script")
    buf = io.StringIO()
    buf.write("<!DOCTYPE html>\n<html>\n<head>\n<meta charset=\"utf-8\">\n")
    buf.write(f"<title>{_escape(title)}</title>\n")
    buf.write(_STYLE)
    buf.write("</head>\n<body>\n<div id=\"meshcat-pane\"></div>\n")
    buf.write(overlay_html)
    buf.write("\n<script>\n")
    buf.write(js)
    buf.write("\n</script>\n<script>\n")
    buf.write("var viewer = new MeshCat.Viewer(document.getElementById(\"meshcat-pane\"));\n")
    buf.write("var aeroshell_scene = [\n")
    buf.write(blobs)
    buf.write("\n];\n")
    buf.write(_REPLAY)
    buf.write("</script>\n</body>\n</html>\n")
    return buf.getvalue()


def _escape(text: str) -> str:
    import html

    return html.escape(str(text), quote=True)


_STYLE = """<style>
body { margin: 0; font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; }
#meshcat-pane { width: 100vw; height: 100vh; overflow: hidden; }
</style>
"""

_REPLAY = """for (var i = 0; i < aeroshell_scene.length; i++) {
  var s = atob(aeroshell_scene[i]);
  var bytes = new Uint8Array(s.length);
  for (var j = 0; j < s.length; j++) { bytes[j] = s.charCodeAt(j); }
  viewer.handle_command_bytearray(bytes);
}
"""


def new_uuid() -> str:
    """A fresh identifier (meshcat objects carry one)."""
    return str(uuid.uuid4())
