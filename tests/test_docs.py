"""The README and the manual in ``docs/`` hold together.

Every relative link in ``README.md``, ``docs/*.md`` and ``bench/README.md`` resolves to a file
(and a ``#anchor`` to a heading of that file, slugged as GitHub slugs it); every ``dvc repro``
and ``dvc exp run`` in a fenced shell block names stages of ``dvc.yaml``, every ``python
path.py`` a script that exists, and every ``python -m rsn.…`` a module under ``src/``. Fast and
offline: it reads text files only.
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
PAGES = [REPO / "README.md", *sorted((REPO / "docs").glob("*.md")), REPO / "bench" / "README.md"]

#: Links to files another change is adding: skipped while the file is missing, checked once it
#: exists.
PENDING = {"reports/figures/claims.png"}

SHELLS = {"bash", "sh", "shell", "console", "zsh"}
FENCE = re.compile(r"^\s*(`{3,}|~{3,})\s*([\w+-]*)")
CODE_SPAN = re.compile(r"(`+)(?!`)([\s\S]*?[^`])\1(?!`)")
LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
REFERENCE = re.compile(r"^\s*\[[^\]]+\]:\s*<?(\S+?)>?(?:\s|$)", re.MULTILINE)
PYTHON_M_RSN = re.compile(r"\bpython3? -m (rsn(?:\.\w+)*)")
RSN_NAME = re.compile(r"`(rsn(?:\.\w+)+)`")
#: Options of ``dvc exp run`` that take a value (the value is no stage).
EXP_RUN_VALUED = {"-S", "--set-param", "-n", "--name", "-j", "--jobs", "-m", "--message"}


def split_markdown(text: str) -> tuple[str, list[tuple[str, str]]]:
    """The prose of `text` (fenced blocks blanked out) and its fenced blocks as (lang, code)."""
    prose: list[str] = []
    blocks: list[tuple[str, str]] = []
    fence: str | None = None
    lang, code = "", []
    for line in text.splitlines():
        match = FENCE.match(line)
        if fence is None and match:
            fence, lang, code = match.group(1), match.group(2).lower(), []
            prose.append("")
        elif fence is not None and line.strip().startswith(fence) and not line.strip(fence[0]):
            blocks.append((lang, "\n".join(code)))
            fence = None
            prose.append("")
        elif fence is not None:
            code.append(line)
            prose.append("")
        else:
            prose.append(line)
    return "\n".join(prose), blocks


def slug(heading: str) -> str:
    """GitHub's anchor for a heading's text: markup dropped, lower case, punctuation removed
    (word characters, hyphens and spaces stay), every space a hyphen."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # links keep their text
    text = re.sub(r"<[^>]+>", "", text).replace("`", "").replace("*", "")
    return re.sub(r"[^\w\- ]", "", text.strip().lower()).replace(" ", "-")


def anchors(page: Path) -> set[str]:
    """Every heading anchor of `page`, repeated headings numbered as GitHub numbers them."""
    prose, _ = split_markdown(page.read_text(encoding="utf-8"))
    seen: dict[str, int] = {}
    out: set[str] = set()
    for line in prose.splitlines():
        match = re.match(r"^ {0,3}#{1,6}\s+(.*?)\s*#*\s*$", line)
        if not match:
            continue
        base = slug(match.group(1))
        n = seen.get(base, 0)
        seen[base] = n + 1
        out.add(base if n == 0 else f"{base}-{n}")
    return out


def links(text: str) -> list[str]:
    """The link targets of `text`'s prose (code blocks and code spans are no links)."""
    prose, _ = split_markdown(text)
    prose = CODE_SPAN.sub("", prose)
    return LINK.findall(prose) + REFERENCE.findall(prose)


def broken_links(page: Path, root: Path = REPO) -> list[str]:
    """The relative links of `page` that name no file, or a heading its target does not have
    (paths in the messages relative to `root`)."""
    bad = []
    for target in links(page.read_text(encoding="utf-8")):
        if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # https:, mailto:, …
            continue
        path, _, anchor = target.partition("#")
        file = (page.parent / path).resolve() if path else page
        name = file.relative_to(root).as_posix() if file.is_relative_to(root) else str(file)
        if not file.exists():
            if name not in PENDING:
                bad.append(f"{target}: no such file")
        elif anchor and (file.suffix != ".md" or anchor not in anchors(file)):
            bad.append(f"{target}: no heading #{anchor} in {name}")
    return bad


def shell_commands(code: str) -> list[list[str]]:
    """The simple commands of a shell block: continuation lines joined, comments dropped, split
    at ``&&``, ``;``, ``|``, redirections and parentheses."""
    commands: list[list[str]] = []
    for line in code.replace("\\\n", " ").splitlines():
        lexer = shlex.shlex(line, posix=True, punctuation_chars=True)
        lexer.whitespace_split = True
        current: list[str] = []
        for token in lexer:
            if token and all(c in "();<>|&" for c in token):
                commands.append(current)
                current = []
            else:
                current.append(token)
        commands.append(current)
    out = []
    for command in commands:
        while command and re.match(r"^[A-Z_][A-Z0-9_]*=", command[0]):  # VAR=value prefixes
            command = command[1:]
        if command:
            out.append(command)
    return out


def dvc_stages() -> set[str]:
    return set(yaml.safe_load((REPO / "dvc.yaml").read_text(encoding="utf-8"))["stages"])


def module_file(name: str) -> Path | None:
    """The file under ``src/`` that ``python -m name`` runs, or None."""
    base = REPO / "src" / Path(*name.split("."))
    if base.with_suffix(".py").is_file():
        return base.with_suffix(".py")
    if (base / "__main__.py").is_file():
        return base / "__main__.py"
    return None


def command_problems(code: str, stages: set[str]) -> list[str]:
    """What a shell block's commands name that does not exist."""
    bad = []
    for command in shell_commands(code):
        text = " ".join(command)
        targets: list[str] = []
        if command[:2] == ["dvc", "repro"]:
            targets = [t for t in command[2:] if not t.startswith("-")]
        elif command[:3] == ["dvc", "exp", "run"]:
            args = iter(command[3:])
            for arg in args:
                if arg in EXP_RUN_VALUED:
                    next(args, None)
                elif not arg.startswith("-"):
                    targets.append(arg)
        elif command[0] in {"python", "python3"} and len(command) > 1:
            if command[1] == "-m" and len(command) > 2 and command[2].split(".")[0] == "rsn":
                if module_file(command[2]) is None:
                    bad.append(f"`{text}`: no module {command[2]} under src/")
            elif command[1].endswith(".py") and not (REPO / command[1]).is_file():
                bad.append(f"`{text}`: no script {command[1]}")
        for target in targets:
            stage = target.rpartition(":")[2] if target.startswith("dvc.yaml:") else target
            if stage not in stages:
                bad.append(f"`{text}`: no stage {stage!r} in dvc.yaml")
    return bad


def defines(source: str, name: str) -> bool:
    """Whether a module's source defines `name` at its top level or as a method or attribute."""
    return re.search(rf"^\s*(?:def|class)\s+{name}\b|^\s*{name}\s*[:=]", source, re.M) is not None


def unresolved_rsn_name(dotted: str) -> str | None:
    """Why the backticked name `dotted` (``rsn.a.b`` or ``rsn.a.b.function``) names nothing
    under ``src/``, or None when it does."""
    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        base = REPO / "src" / Path(*parts[:cut])
        file = base.with_suffix(".py")
        if not file.is_file():
            file = base / "__init__.py"
        if file.is_file():
            rest = parts[cut:]
            if not rest:
                return None
            if len(rest) == 1 and defines(file.read_text(encoding="utf-8"), rest[0]):
                return None
            return f"{dotted}: {'.'.join(rest)} is not defined in {file.relative_to(REPO)}"
    return f"{dotted}: no such module under src/"


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(REPO).as_posix())
def test_every_relative_link_resolves(page: Path) -> None:
    bad = broken_links(page)
    assert not bad, "\n".join(bad)


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(REPO).as_posix())
def test_shell_blocks_name_real_stages_scripts_and_modules(page: Path) -> None:
    stages = dvc_stages()
    _, blocks = split_markdown(page.read_text(encoding="utf-8"))
    bad = [p for lang, code in blocks if lang in SHELLS for p in command_problems(code, stages)]
    assert not bad, "\n".join(bad)


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(REPO).as_posix())
def test_every_python_m_rsn_and_rsn_name_exists(page: Path) -> None:
    text = page.read_text(encoding="utf-8")
    bad = [f"python -m {m}" for m in PYTHON_M_RSN.findall(text) if module_file(m) is None]
    bad += [why for name in RSN_NAME.findall(text) if (why := unresolved_rsn_name(name))]
    assert not bad, "\n".join(bad)


def test_the_readme_is_an_entrance_to_docs() -> None:
    readme = (REPO / "README.md").read_text(encoding="utf-8")
    assert len(readme.splitlines()) <= 220, "README.md is the entrance; the manual is docs/"
    _, blocks = split_markdown(readme)
    first = blocks[0][1].splitlines()
    assert [line.split()[:2] for line in first] == [["make", "repro"], ["make", "test"]]
    # CI runs the README's test command.
    ci = (REPO / ".ci" / "run").read_text(encoding="utf-8").splitlines()
    assert "make test" in ci
    # The claims figure follows the generated claims block.
    figure = "![The paper's level claims beside ours](reports/figures/claims.png)"
    assert f"<!-- claims:end -->\n\n{figure}" in readme
    # Every page of the manual is linked from the README or the docs index.
    linked = {
        (page.parent / target.partition("#")[0]).resolve()
        for page in (REPO / "README.md", REPO / "docs" / "README.md")
        for target in links(page.read_text(encoding="utf-8"))
    }
    assert sorted(p.name for p in (REPO / "docs").glob("*.md") if p not in linked) == []


# The checks themselves: they find what they are for.


def test_slugs_follow_github() -> None:
    assert slug("The paper's claims, and whether they hold here") == (
        "the-papers-claims-and-whether-they-hold-here"
    )
    assert slug("Clearing a whole tray (`grasp_tray`, beyond the paper)") == (
        "clearing-a-whole-tray-grasp_tray-beyond-the-paper"
    )
    assert slug("rsn — reproducing") == "rsn--reproducing"


def test_a_broken_link_or_anchor_is_found(tmp_path: Path) -> None:
    (tmp_path / "other.md").write_text("# A heading\n\n## Twice\n\n## Twice\n")
    page = tmp_path / "page.md"
    page.write_text(
        "[ok](other.md#a-heading) [ok](other.md#twice-1) [ok](#here) `[code](nowhere.md)`\n"
        "[gone](missing.md) [bad anchor](other.md#no-such) [web](https://example.org)\n\n"
        "# Here\n\n```bash\n[x](inside-code.md)\n```\n"
    )
    assert broken_links(page, root=tmp_path.resolve()) == [
        "missing.md: no such file",
        "other.md#no-such: no heading #no-such in other.md",
    ]


def test_a_missing_stage_script_or_module_is_found() -> None:
    code = (
        "dvc repro grasp_analyse && dvc repro no_such_stage\n"
        "dvc exp run --queue -S 'a.b=[1,2]' -S x=1 \\\n  segment_report typo_stage  # a comment\n"
        "python stages/grasp_analyse.py grasp.source=logs; python stages/nope.py\n"
        "OPENBLAS_CORETYPE=Haswell python -m rsn.pipeline.sweep --dvc-exps | head\n"
        "python -m rsn.no.such.module\n"
    )
    assert command_problems(code, dvc_stages()) == [
        "`dvc repro no_such_stage`: no stage 'no_such_stage' in dvc.yaml",
        "`dvc exp run --queue -S a.b=[1,2] -S x=1 segment_report typo_stage`:"
        " no stage 'typo_stage' in dvc.yaml",
        "`python stages/nope.py`: no script stages/nope.py",
        "`python -m rsn.no.such.module`: no module rsn.no.such.module under src/",
    ]
    assert unresolved_rsn_name("rsn.grasp.perception.pose.estimate_pose") is None
    assert unresolved_rsn_name("rsn.grasp.perception.pose.no_such_function") is not None
