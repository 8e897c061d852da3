"""DOT export of an instruction graph, drawn like the thesis's instruction trees (figs 6.4–6.20):
node number, type and a short text of its sentence; true edges solid, false edges dashed, back
edges drawn bold; the instructions a macro made are grouped in a cluster named after it."""

from __future__ import annotations

from nlgraph.verify.cfg import CONDITIONAL, edges

SHAPES = {"check": "diamond", "check_alt": "diamond", "check_fin": "box", "loop": "hexagon",
          "loop_wait": "octagon", "get": "box", "set": "box", "run": "box"}
MAX_LABEL = 34


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def _short(text: str) -> str:
    text = " ".join(text.split())
    return text if len(text) <= MAX_LABEL else text[: MAX_LABEL - 1] + "…"


def _what(ins: dict) -> str:
    """A few words for instructions without source text (hand-written arrays)."""
    params = ins.get("parameters", {})
    if ins.get("inst_type") in CONDITIONAL:
        return f"{params.get('param_1')} {params.get('equality')} {params.get('param_2')}"
    if ins.get("inst_type") in ("get", "set"):
        return str(params.get("get_param") or params.get("set_param"))
    for node in ("movement", "pan", "timer"):
        if isinstance(ins.get(node), dict):
            return f"{node} " + " ".join(f"{v}" for k, v in ins[node].items() if k != "inst_count")
    return ""


def to_dot(instructions: list[dict], title: str = "mission") -> str:
    lines = [f"digraph {_quote(title)} {{",
             '  graph [rankdir=TB, fontname="Helvetica", labelloc=t, label=' + _quote(title) + "];",
             '  node [fontname="Helvetica", fontsize=10, style=filled, fillcolor="#f4f4f4"];',
             '  edge [fontname="Helvetica", fontsize=9];',
             '  END [shape=doublecircle, label="END", fillcolor="#dddddd"];']
    clusters: list[tuple[str, list[int]]] = []
    for index, ins in enumerate(instructions):
        source = ins.get("source") if isinstance(ins.get("source"), dict) else {}
        macro = source.get("macro")
        key = f"{macro}@{source.get('line')}:{source.get('column')}" if macro else None
        if key and clusters and clusters[-1][0] == key:
            clusters[-1][1].append(index)
        elif key:
            clusters.append((key, [index]))
    in_cluster = {i for _, members in clusters for i in members}

    def node_line(index: int, ins: dict) -> str:
        source = ins.get("source") if isinstance(ins.get("source"), dict) else {}
        text = _short(source.get("text") or _what(ins))
        label = f"{index} {ins.get('inst_type')}\n{text}"
        shape = SHAPES.get(ins.get("inst_type"), "box")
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
