"""The type stubs (python/torq.pyi, copied beside the module) name exactly what the module
has: every public function and class, and every public member of each class."""
import ast
import pathlib

import torq

STUBS = pathlib.Path(torq.__file__).with_name("torq.pyi")
ALIASES = {"ArrayLike", "Array", "Frame", "ContactSpec", "SolutionLike", "Gain"}  # the stubs' own type names


def public(names):
    return {name for name in names if not name.startswith("_")}


def test_stubs_match_the_module():
    tree = ast.parse(STUBS.read_text())
    top = {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            top[node.name] = node
    module_names = public(name for name in dir(torq) if not isinstance(getattr(torq, name),
                                                                       type(ast)))
    assert set(top) == module_names, (set(top) ^ module_names)
    for name, node in top.items():
        if isinstance(node, ast.ClassDef):
            stubbed = public(member.name for member in node.body
                             if isinstance(member, ast.FunctionDef))
            actual = public(vars(getattr(torq, name)))
            assert stubbed == actual, (name, stubbed ^ actual)
    assert not ALIASES & module_names
