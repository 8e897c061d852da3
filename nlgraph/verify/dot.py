"""DOT export of an instruction graph, drawn like the thesis's instruction trees (figs 6.4–6.20):
node number, type and a short text of its sentence; true edges solid, false edges dashed, back
edges drawn bold; the instructions a macro made are grouped in a cluster named after it."""

from __future__ import annotations

from collections.abc import Sequence
from nlgraph.instruction import InstructionLike, source_of
from nlgraph.conditions import describe
from nlgraph.verify.cfg import CONDITIONAL, edges

SHAPES = {"check": "diamond", "check_alt": "diamond", "check_fin": "box", "loop": "hexagon",
          "loop_wait": "octagon", "get": "box", "set": "box", "run": "box"}
MAX_LABEL = 34


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def _short(text: str) -> str:
    text = " ".join(text.split())
    return text if len(text) <= MAX_LABEL else text[: MAX_LABEL - 1] + "…"


def describe_instruction(ins: InstructionLike) -> str:
    """A few words for what an instruction does: for macro expansions and hand-written arrays."""
    params = ins.get("parameters", {})
    kind = ins.get("inst_type")
    if kind in CONDITIONAL:
        return describe(params, lambda p: f"{p.get('param_1')} {p.get('equality')} {p.get('param_2')}")
    if kind == "get":
        return f"get {params.get('get_param')}"
    if kind == "set":
        return f"set {params.get('set_param')} = {params.get('value')}"
    if kind == "check_fin":
        return "otherwise"
    words = []
    movement, pan, timer = ins.get("movement"), ins.get("pan"), ins.get("timer")
    if isinstance(movement, dict):
        direction = str(movement.get("direction", "")).replace("_", " ")
        verb = "" if direction in ("stop",) or direction.startswith("veer") else \
            "move " if direction in ("forward", "backward") else "turn "
        extra = f" {movement['angle']:g}°" if isinstance(movement.get("angle"), (int, float)) else \
            f" {movement['distance']:g} in" if isinstance(movement.get("distance"), (int, float)) else ""
        if isinstance(movement.get("speed"), (int, float)):
            extra += f" at {movement['speed']:g}%"
        words.append(f"{verb}{direction}{extra}")
    if isinstance(pan, dict):
        words.append(f"pan {pan.get('direction')}")
    if isinstance(timer, dict) and isinstance(timer.get("time"), (int, float)):
        waits = isinstance(params.get("timer"), dict) and params["timer"].get("status") == "active"
        words.append(f"for {timer['time']:g} s" if waits else f"start a {timer['time']:g} s timer")
    return " ".join(words)


def to_dot(instructions: Sequence[InstructionLike], title: str = "mission") -> str:
    lines = [f"digraph {_quote(title)} {{",
             '  graph [rankdir=TB, fontname="Helvetica", labelloc=t, label=' + _quote(title) + "];",
             '  node [fontname="Helvetica", fontsize=10, style=filled, fillcolor="#f4f4f4"];',
             '  edge [fontname="Helvetica", fontsize=9];',
             '  END [shape=doublecircle, label="END", fillcolor="#dddddd"];']
    clusters: list[tuple[str, list[int]]] = []
    for index, ins in enumerate(instructions):
        source = source_of(ins)
        macro = source.get("macro")
        key = f"{macro}@{source.get('line')}:{source.get('column')}" if macro else None
        if key and clusters and clusters[-1][0] == key:
            clusters[-1][1].append(index)
        elif key:
            clusters.append((key, [index]))
    in_cluster = {i for _, members in clusters for i in members}

    def node_line(index: int, ins: InstructionLike) -> str:
        source = source_of(ins)
        text = _short(describe_instruction(ins) if source.get("macro") or not source.get("text") else source["text"])
        label = f"{index} {ins.get('inst_type')}\n{text}"
        shape = SHAPES.get(str(ins.get("inst_type")), "box")
        return f"  n{index} [shape={shape}, label={_quote(label)}];"

    for index, ins in enumerate(instructions):
        if index not in in_cluster:
            lines.append(node_line(index, ins))
    for number, (key, members) in enumerate(clusters):
        name = key.split("@")[0]
        lines.append(f"  subgraph cluster_{number} {{")
        lines.append(f'    label={_quote("macro: " + name)}; style="rounded,dashed"; color="#7a7a7a";')
        lines.extend("  " + node_line(i, instructions[i]) for i in members)
        lines.append("  }")
    for index, ins in enumerate(instructions):
        for target, kind in edges(ins):
            name = "END" if target == "END" else f"n{target}"
            attributes = []
            if kind == "false":
                attributes += ["style=dashed", 'label="F"']
            elif kind == "true":
                attributes += ['label="T"']
            if isinstance(target, int) and target <= index:
                attributes += ["color=\"#1f5fbf\"", "penwidth=2", "constraint=false"]
            lines.append(f"  n{index} -> {name} [{', '.join(attributes)}];" if attributes else f"  n{index} -> {name};")
    lines.append("}")
    return "\n".join(lines) + "\n"
