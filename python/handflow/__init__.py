"""handflow from Python: run a graph with numpy out, write a node in Python, test one node.

    import handflow
    g = handflow.Graph("graphs/synthetic_preview.yaml", set={"camera.sequence": "palm_pose"})
    for f in g.run(frames=10, tap=["camera.color", "camera.truth"]):
        f["camera.color"]        # a read-only numpy view of the packet's pixels
        f["camera.truth"]        # a dict: the fields of the packet's JSONL line

See the README's "Python API" section, and python/examples/.
"""

import inspect as _inspect

from ._handflow import Graph, NodeRunner, Run, bench, nodes
from ._handflow import eval  # noqa: A001 -- the name of the CLI command
from ._handflow import _register_node

__all__ = ["Graph", "NodeRunner", "Run", "bench", "eval", "nodes", "node", "GraphError",
           "NodeError"]


class GraphError(ValueError):
    """A graph or argument problem found before anything ran (`handflow validate`'s errors).

    `file`, `line` and `col` locate it when it is in a file (else None); `location` is
    "file:line:col"; str(e) is the whole message, location first.
    """

    def __init__(self, message, file=None, line=None, col=None):
        super().__init__(message)
        self.message, self.file, self.line, self.col = message, file, line, col

    @property
    def location(self):
        return None if self.file is None else f"{self.file}:{self.line}:{self.col}"


class NodeError(RuntimeError):
    """A node failed while the graph ran: `node` (its id) and `frame` say which and where.

    The frames before `frame` were delivered and every node was closed. For a Python node,
    __cause__ is the exception it raised.
    """

    def __init__(self, message, node=None, frame=None):
        super().__init__(message)
        self.message, self.node, self.frame = message, node, frame


class _FunctionNode:
    """A node made of a function: fn(**inputs, **params) per frame."""

    def __init__(self, fn, params):
        self._fn, self._params = fn, params

    def open(self, node_id, out_dir):
        pass

    def process(self, inputs):
        return self._fn(**inputs, **self._params)

    def close(self):
        pass

    def reset(self):
        pass


class _ClassNode:
    """A node made of a class: cls(), then open(**params), process(**inputs), close(), reset()."""

    def __init__(self, cls, params):
        self._obj, self._params = cls(), params

    def open(self, node_id, out_dir):
        if hasattr(self._obj, "open"):
            self._obj.open(**self._params)

    def process(self, inputs):
        return self._obj.process(**inputs)

    def close(self):
        if hasattr(self._obj, "close"):
            self._obj.close()

    def reset(self):
        if hasattr(self._obj, "reset"):
            self._obj.reset()


def node(name, inputs=None, outputs=None, params=None, summary=None):
    """Registers a Python node type usable in graphs run from this process.

        @handflow.node("brighten", inputs={"image": "Mat"}, outputs={"image": "Mat"},
                       params={"gain": 1.5})
        def brighten(image, gain):
            return np.clip(image * gain, 0, 255).astype(np.uint8)

    On a function: called per frame with every input (None when empty) and every parameter as
    keyword arguments. On a class: instantiated with no arguments; open(**params) before the
    first frame, process(**inputs) per frame, close() after the last, reset() between streams
    (each optional but process). The result is None (every output empty), a dict
    {output: value}, or, with one output, its value. Ports are typed by name ("Mat", "bool",
    "int", "double", "string", or a C++ type such as "Fingertip" for inputs, which arrive as
    their JSON form); outputs are Mat, bool, int, double or string. `params` maps a name to its
    default or to {"default": v, "doc": ..., "min": ..., "max": ..., "choices": [...]}.

    The node is serial (frames in order, one at a time) and runs with the GIL held; an exception
    stops the run as a C++ node's error does: Graph.run raises NodeError naming the node and the
    frame, with the exception as its __cause__.
    """
    inputs, outputs, params = dict(inputs or {}), dict(outputs or {}), dict(params or {})

    def register(obj):
        names = list(inputs) + list(params)
        clash = {n for n in names if names.count(n) > 1}
        if clash:
            raise ValueError(f"node '{name}': {sorted(clash)} name both an input and a parameter")
        if _inspect.isclass(obj):
            if not callable(getattr(obj, "process", None)):
                raise TypeError(f"node '{name}': class {obj.__name__} has no process(**inputs)")
            if params and not callable(getattr(obj, "open", None)):
                raise TypeError(f"node '{name}': class {obj.__name__} declares params but has "
                                "no open(**params) to receive them")

            def factory(values):
                return _ClassNode(obj, values)
        elif callable(obj):
            def factory(values):
                return _FunctionNode(obj, values)
        else:
            raise TypeError(f"node '{name}': @handflow.node decorates a function or a class")
        doc = summary or (_inspect.getdoc(obj) or "").split("\n\n")[0].replace("\n", " ")
        _register_node(name, inputs, outputs, params, doc, factory)
        return obj

    return register
