"""A tree file copied elsewhere with some of its node ports set: on the parsed YAML, never its text.

:func:`copy_tree` loads a tree, makes every relative path in it (``world.scene``,
``world.robot``/``world.robot.urdf``, ``include``, a leaf's ``model``) absolute against the
folder of the tree it came from, so the copy runs from any folder, lets the caller set ports
(:func:`nodes` finds the nodes of a kind in the order the file writes them), and writes it.
A scene setting is better given as a ``--world`` override (:func:`arbor.world_overrides`,
``run_tree(world=…)``) than written into a copy.

The YAML is read and written with YAML 1.2's core schema, as the tree loader (serde_yaml) reads
it: ``on``, ``yes`` and ``no`` are strings (``on_top: { object: cubeA, on: cubeB }``), ``1e-3``
a number. Comments are not kept.
"""

import os
import re

import yaml

class _Loader(yaml.SafeLoader):
    pass


class _Dumper(yaml.SafeDumper):
    pass


def _core_schema(cls):
    """Replaces PyYAML's YAML 1.1 implicit types (yes/no/on/off booleans, sexagesimal and
    0-prefixed octal numbers, timestamps, ``=``) with YAML 1.2's core schema."""
    drop = {"tag:yaml.org,2002:bool", "tag:yaml.org,2002:int", "tag:yaml.org,2002:float",
            "tag:yaml.org,2002:timestamp", "tag:yaml.org,2002:value"}
    cls.yaml_implicit_resolvers = {
        k: [(tag, rx) for tag, rx in v if tag not in drop]
        for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()
    }
    cls.add_implicit_resolver("tag:yaml.org,2002:bool",
                              re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"), list("tTfF"))
    cls.add_implicit_resolver("tag:yaml.org,2002:int",
                              re.compile(r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$"),
                              list("-+0123456789"))
    cls.add_implicit_resolver(
        "tag:yaml.org,2002:float",
        re.compile(r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
                   r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$"),
        list("-+.0123456789"))


_core_schema(_Loader)
_core_schema(_Dumper)


def _int(loader, node):
    v = loader.construct_scalar(node)
    sign = -1 if v.startswith("-") else 1
    v = v.lstrip("+-")
    if v.startswith("0o"):
        return sign * int(v[2:], 8)
    if v.startswith("0x"):
        return sign * int(v[2:], 16)
    return sign * int(v, 10)


def _float(loader, node):
    v = loader.construct_scalar(node)
    low = v.lower()
    if low.endswith(".inf"):
        return float("-inf") if low.startswith("-") else float("inf")
    if low == ".nan":
        return float("nan")
    return float(v)


def _bool(loader, node):
    return loader.construct_scalar(node).lower() == "true"


_Loader.add_constructor("tag:yaml.org,2002:int", _int)
_Loader.add_constructor("tag:yaml.org,2002:float", _float)
_Loader.add_constructor("tag:yaml.org,2002:bool", _bool)


def load(path):
    """A tree (or scene) file as plain dicts, lists and scalars."""
    with open(path) as f:
        return yaml.load(f, Loader=_Loader)


def dump(doc, path):
    """Writes `doc` as YAML to `path`, whole or not at all (a temporary file, then renamed)."""
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        yaml.dump(doc, f, Dumper=_Dumper, sort_keys=False, default_flow_style=False,
                  allow_unicode=True, width=1000)
    os.replace(tmp, path)
    return path


def _node_roots(doc):
    """The root nodes of the document: ``tree:`` and each of ``subtrees:``."""
    if not isinstance(doc, dict):
        return []
    roots = [doc["tree"]] if "tree" in doc else []
    subtrees = doc.get("subtrees")
    if isinstance(subtrees, dict):
        roots += list(subtrees.values())
    return roots


def absolute_paths(doc, folder):
    """Makes each relative path of `doc` absolute against `folder`, the folder of the file that
    wrote it, in place: ``include``, ``world.scene``, ``world.robot`` (a URDF) or
    ``world.robot.urdf``, and every node's ``model`` port (a blackboard reference, ``{key}``,
    stays). Returns `doc`."""

    def fix(v):
        if isinstance(v, str) and v and not os.path.isabs(v) and not v.startswith("{"):
            return os.path.normpath(os.path.join(folder, v))
        if isinstance(v, list):
            return [fix(x) for x in v]
        return v

    def models(v):
        if isinstance(v, dict):
            for k, x in v.items():
                if k == "model" and isinstance(x, str):
                    v[k] = fix(x)
                else:
                    models(x)
        elif isinstance(v, list):
            for x in v:
                models(x)

    if not isinstance(doc, dict):
        return doc
    if isinstance(doc.get("include"), (str, list)):
        doc["include"] = fix(doc["include"])
    world = doc.get("world")
    if isinstance(world, dict):
        if isinstance(world.get("scene"), str):
            world["scene"] = fix(world["scene"])
        robot = world.get("robot")
        if isinstance(robot, str):
            world["robot"] = fix(robot)
        elif isinstance(robot, dict) and isinstance(robot.get("urdf"), str):
            robot["urdf"] = fix(robot["urdf"])
    for root in _node_roots(doc):
        models(root)
    return doc


def nodes(doc, kind):
    """The ports (a dict, changed in place by the caller) of every node of `kind` under the
    document's ``tree:`` and ``subtrees:``, in the order the file writes them."""
    found = []

    def walk(v):
        if isinstance(v, dict):
            for k, x in v.items():
                if k == kind and isinstance(x, dict):
                    found.append(x)
                walk(x)
        elif isinstance(v, list):
            for x in v:
                walk(x)

    for root in _node_roots(doc):
        walk(root)
    return found


def copy_tree(src, dst, edit=None):
    """Writes the tree `src` as `dst`, its relative paths made absolute against `src`'s folder
    and `edit(doc)` applied to the parsed document first (it sets ports, e.g. through
    :func:`nodes`, and may raise ``SystemExit`` when the tree lacks what it sets); returns `dst`."""
    doc = absolute_paths(load(src), os.path.dirname(os.path.abspath(src)))
    if edit is not None:
        edit(doc)
    return dump(doc, dst)


def set_port(doc, kinds, port, value, src="tree", count=None):
    """Sets `port` to `value` on every node of `kinds` (a kind or several) that has that port;
    exits naming `src` if none has it, or if `count` is given and not that many do."""
    kinds = (kinds,) if isinstance(kinds, str) else tuple(kinds)
    hit = [n for k in kinds for n in nodes(doc, k) if port in n]
    if not hit or (count is not None and len(hit) != count):
        kind = " or ".join(f"`{k}`" for k in kinds)
        want = f"{count} {kind} node(s)" if count is not None else f"a {kind} node"
        raise SystemExit(f"{src}: expected {want} with `{port}`, found {len(hit)}")
    for n in hit:
        n[port] = value
    return hit
