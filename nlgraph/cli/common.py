"""What every command shares: reading missions, compiling and verifying them, reporting
diagnostics, writing outputs, exit codes. Commands import this; this imports only the library."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path

from nlgraph.instruction import Instruction, InstructionLike
from nlgraph.compiler import Compiled, compile_mission
from nlgraph.diagnostics import CompileError, Diagnostic, Source, fail, has_errors, render
from nlgraph.grammar.lexicon import Lexicon, load_lexicon

EXIT_OK, EXIT_ERRORS, EXIT_USAGE = 0, 1, 2
EXIT_INTERNAL = 70  # a bug in nlgraph, not in the input (sysexits EX_SOFTWARE)
MAX_INPUT_BYTES = 4 * 1024 * 1024  # docs/limits.md: a mission of 4 MiB compiles in about 20 s


class UsageError(Exception):
    """Bad arguments or unreadable files: exit code 2."""


@dataclass(slots=True)
class FileResult:
    """One mission file after compiling (and, when it compiled, verifying)."""

    name: str
    source: Source | None
    compiled: Compiled | None
    diagnostics: list[Diagnostic] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return self.compiled is not None and not has_errors(self.diagnostics)

    def mission(self) -> Mission | None:
        """The mission, when it compiled and verified without errors."""
        return Mission(self.name, self.compiled, self.diagnostics) if self.ok and self.compiled else None

    def shown_source(self) -> Source:
        return self.source or Source(self.name, "")


@dataclass(frozen=True, slots=True)
class Mission:
    """A mission file that compiled and verified without errors (warnings may remain)."""

    name: str
    compiled: Compiled
    diagnostics: list[Diagnostic]

    @property
    def instructions(self) -> list[Instruction]:
        return self.compiled.instructions

    @property
    def world(self) -> str | None:
        """The world its `# world:` comment names, if any."""
        return self.compiled.program.world if self.compiled.program else None

    @property
    def turning_radius(self) -> float | None:
        """The turning radius its `# turning-radius:` line names (the rover it was written for), if any."""
        return self.compiled.program.turning_radius if self.compiled.program else None

    @property
    def pivots(self) -> tuple:
        """Where it says a turn is `in place` (spans)."""
        return self.compiled.program.pivots if self.compiled.program else ()


def read_capped(path: str, limit: int) -> bytes:
    """At most limit + 1 bytes of a file or stdin: enough to know it is too big, never more
    (a device such as /dev/zero never ends)."""
    if path == "-":
        return sys.stdin.buffer.read(limit + 1)
    with open(path, "rb") as handle:
        return handle.read(limit + 1)


def read_text(path: str) -> tuple[str, str | None, Diagnostic | None]:
    """(name, text, diagnostic): text is None when the file is not a readable UTF-8 mission."""
    name = "<stdin>" if path == "-" else path
    try:
        data = read_capped(path, MAX_INPUT_BYTES)
    except IsADirectoryError:
        raise UsageError(f"{path}: is a directory; give a mission file") from None
    except OSError as exc:
        raise UsageError(f"{path}: cannot read ({exc.strerror or exc})") from None
    if len(data) > MAX_INPUT_BYTES:
        return name, None, fail("E002", f"the file is larger than {MAX_INPUT_BYTES} bytes, the limit",
                                help="split the mission into smaller files")
    if b"\x00" in data:
        return name, None, fail("E002", "this is a binary file, not a mission text",
                                help="give a plain-text file with one English instruction per line")
    try:
        # a line ends at \r\n (Windows) or a lone \r (classic Mac) as at \n: read as \n, so lines and columns hold
        return name, data.decode("utf-8-sig").replace("\r\n", "\n").replace("\r", "\n"), None
    except UnicodeDecodeError as exc:
        source = Source(name, data[: exc.start].decode("utf-8", "replace"))
        span = source.span(len(source.text), len(source.text) + 1)
        return name, None, fail("E002", f"the file is not UTF-8 text (bad byte at offset {exc.start})", span,
                                "save the file as UTF-8")


def lexicon_option(parser) -> None:
    parser.add_argument("--lexicon", action="append", metavar="FILE",
                        help="extra lexicon file with synonyms (repeatable; see docs/lexicon.md)")


def lexicon_of(args) -> Lexicon:
    """The built-in lexicon plus NLGRAPH_LEXICON's files and --lexicon's, in that order."""
    paths = [p for p in os.environ.get("NLGRAPH_LEXICON", "").split(os.pathsep) if p]
    paths += list(getattr(args, "lexicon", None) or [])
    return load_lexicon(tuple(paths))


def print_diagnostics(diagnostics, source: Source, stream) -> None:
    for diagnostic in diagnostics:
        print(render(diagnostic, source), file=stream)


def verified(instructions: Sequence[InstructionLike] | None, source: Source | None, diagnostics: list[Diagnostic]) -> list[Diagnostic]:
    """The diagnostics plus the verifier's findings, in source order (verified only when the
    instructions exist and nothing before was an error)."""
    from nlgraph.verify import verify_instructions

    if instructions is None or has_errors(diagnostics):
        return diagnostics
    found = diagnostics + verify_instructions(instructions, source)
    return sorted(found, key=lambda d: (d.span.line, d.span.column))


def check_file(path: str, args) -> FileResult:
    """Compile one mission and verify what it compiled to: what every command that takes a
    mission needs, so `compile`, `graph`, `explain` and `run` refuse exactly what `check` calls an error."""
    name, text, problem = read_text(path)
    if text is None:
        return FileResult(name, None, None, [problem] if problem else [])
    try:
        compiled = compile_mission(text, name, lexicon_of(args))
    except CompileError as error:  # a broken user lexicon file
        return FileResult(name, None, None, error.diagnostics)
    instructions = compiled.instructions if compiled.ok else None
    diagnostics = verified(instructions, compiled.source, list(compiled.diagnostics))
    if compiled.program and compiled.program.world and not getattr(args, "world", None) \
            and not getattr(args, "worlds", None):  # (a world given to the run stands in for the line)
        diagnostics += _world_line_problems(compiled.program.world, path, compiled.source)
    return FileResult(name, compiled.source, compiled, diagnostics)


def world_of_line(directive: str, mission_path: str) -> str:
    """The world a mission's `# world:` line names: a built-in world, or a file in the mission's own
    folder (no `..`, no absolute path, so a mission file cannot make nlgraph open files elsewhere).
    Raises ValueError saying why there is none."""
    from nlgraph.sim.world import builtin_worlds

    if directive in builtin_worlds():
        return directive
    relative, shown = Path(directive), _shown_name(directive)
    if mission_path == "-":
        raise ValueError(f"`# world: {shown}`: a mission read from standard input can name only a built-in world")
    if relative.is_absolute() or ".." in relative.parts:
        raise ValueError(f"`# world: {shown}` must be a built-in world or a file in the mission's own folder")
    path = Path(mission_path).parent / relative
    try:
        found = path.is_file()
    except (OSError, ValueError) as exc:  # a name too long for the file system, a NUL in it
        raise ValueError(f"`# world: {shown}` is no file name this system can open "
                         f"({exc.__class__.__name__})") from None
    if not found:
        known = [name for name in builtin_worlds() if name.lower() == directive.lower()]
        raise ValueError(f"no world named `{shown}`" + (f" (world names keep their case: `{known[0]}`)" if known else
                                                             f": no built-in world, and no file {path}"))
    return str(path)


def _shown_name(name: str) -> str:
    return name if len(name) <= 60 else name[:57] + "…"


def _world_line_problems(directive: str, mission_path: str, source: Source) -> list[Diagnostic]:
    """E011 at the mission's `# world:` line when it names no world a run could load."""
    from nlgraph.grammar.sentences import header_directive
    from nlgraph.sim.world import builtin_worlds

    try:
        world_of_line(directive, mission_path)
    except ValueError as problem:
        found = header_directive(source.text, "world")
        start = found[1] if found else 0
        return [fail("E011", str(problem), source.span(start, start + len(directive)),
                     f"name a built-in world ({', '.join(builtin_worlds())}), a world file beside the mission, "
                     "or give the world to the run: `nlgraph run mission.txt --world PATH`")]
    return []


def compile_or_report(args, path: str | None = None) -> Mission | None:
    """check_file with its diagnostics on stderr; None when the mission has errors."""
    result = check_file(path or args.file, args)
    print_diagnostics(result.diagnostics, result.shown_source(), sys.stderr)
    return result.mission()


def write_output(data: str | bytes | Iterable[str], out: str | None) -> None:
    """Standard output, or the file `out` written whole: to a temporary file beside it, renamed
    when complete, so a failure never leaves half a file or destroys the old one. Text may come
    in pieces (`json.JSONEncoder.iterencode`): a large array is then never one string in memory."""
    if out in (None, "-"):
        if isinstance(data, bytes):
            sys.stdout.buffer.write(data)
        else:
            sys.stdout.writelines([data] if isinstance(data, str) else data)
        return
    target = Path(out)
    temporary = target.with_name(f".{target.name}.{os.getpid()}.tmp")
    try:
        if isinstance(data, bytes):
            temporary.write_bytes(data)
        else:
            with temporary.open("w", encoding="utf-8") as handle:
                handle.writelines([data] if isinstance(data, str) else data)
        os.replace(temporary, target)
    except OSError as exc:
        temporary.unlink(missing_ok=True)
        raise UsageError(f"{out}: cannot write ({exc.strerror or exc})") from None
