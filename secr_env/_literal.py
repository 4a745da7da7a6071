"""Python-literal values of rl-zoo3 hyper-parameter files, read without ``eval``.

rl-zoo3 writes some values as Python expressions (``policy_kwargs: "dict(net_arch=[64, 64],
activation_fn=nn.Tanh)"``, ``--hyperparams gamma:0.98``) and evaluates them with ``eval``. A
hyper-parameter file may come from anywhere, so secr-env reads the same syntax with a parser that
accepts only data: numbers, strings, booleans, ``None``, lists, tuples, dicts, ``dict(k=v, ...)``
and torch activation classes named ``nn.X`` / ``th.nn.X`` / ``torch.nn.X``.
"""

from __future__ import annotations

import ast
from typing import Any

_TORCH_PREFIXES = (("nn",), ("th", "nn"), ("torch", "nn"))


def _torch_module_class(parts: tuple[str, ...], source: str) -> Any:
    if len(parts) < 2 or parts[:-1] not in _TORCH_PREFIXES:
        raise ValueError(
            f"{source}: {'.'.join(parts)!r} is not allowed: only torch.nn classes (nn.Tanh, ...)"
        )
    import torch.nn

    cls = getattr(torch.nn, parts[-1], None)
    if not (isinstance(cls, type) and issubclass(cls, torch.nn.Module)):
        raise ValueError(f"{source}: torch.nn has no module class {parts[-1]!r}")
    return cls


def _dotted(node: ast.expr) -> tuple[str, ...] | None:
    if isinstance(node, ast.Name):
        return (node.id,)
    if isinstance(node, ast.Attribute):
        head = _dotted(node.value)
        return None if head is None else (*head, node.attr)
    return None


def _value(node: ast.expr, source: str) -> Any:
    if isinstance(node, ast.Constant):
        return node.value
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub | ast.UAdd):
        operand = _value(node.operand, source)
        if isinstance(operand, bool) or not isinstance(operand, int | float):
            raise ValueError(f"{source}: a sign applies to numbers only")
        return -operand if isinstance(node.op, ast.USub) else operand
    if isinstance(node, ast.List):
        return [_value(e, source) for e in node.elts]
    if isinstance(node, ast.Tuple):
        return tuple(_value(e, source) for e in node.elts)
    if isinstance(node, ast.Dict):
        if any(k is None for k in node.keys):
            raise ValueError(f"{source}: '**' unpacking is not allowed")
        pairs = zip(node.keys, node.values, strict=True)
        return {_value(k, source): _value(v, source) for k, v in pairs}  # type: ignore[arg-type]
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "dict":
        if node.args or any(k.arg is None for k in node.keywords):
            raise ValueError(f"{source}: dict(...) takes keyword arguments only")
        return {k.arg: _value(k.value, source) for k in node.keywords}
    parts = _dotted(node)
    if parts is not None:
        return _torch_module_class(parts, source)
    raise ValueError(
        f"{source}: {ast.unparse(node)!r} is not a literal (allowed: numbers, strings, True, "
        "False, None, lists, tuples, dicts, dict(k=v), nn.<Activation>)"
    )


def parse_literal(text: str, source: str = "value") -> Any:
    """The value of ``text`` written as a Python literal (see the module docstring).

    Raises ValueError naming ``source`` for anything else (a function call, a name, an operator):
    nothing in ``text`` is executed.
    """
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError:
        raise ValueError(f"{source}: {text!r} is not a Python literal") from None
    return _value(tree.body, source)


def parse_key_values(items: list[str], source: str) -> dict[str, Any]:
    """rl-zoo3's ``key:value`` command-line pairs (``gamma:0.98 policy_kwargs:"dict(...)"``),
    each value a Python literal; a string value needs quotes (``learning_rate:"'lin_3e-4'"``)."""
    out: dict[str, Any] = {}
    for item in items:
        key, sep, value = item.partition(":")
        if not sep or not key.isidentifier():
            raise ValueError(f"{source}: {item!r} is not key:value (e.g. gamma:0.98)")
        out[key] = parse_literal(value, f"{source} {key}")
    return out
