"""docs/cli.md lists exactly the options that each command's --help lists, in the same sections.

The command is TRIGRASP_CLI (conftest.cli_path). A command whose executable was not built
(smooth without Ipopt, plan-cloud without PCL, label without HDF5, simulate without MuJoCo) is skipped, saying so.
"""

import os
import re
import subprocess

import pytest

from conftest import ROOT, cli_path

DOC = os.path.join(ROOT, "docs", "cli.md")

COMMANDS = ["info", "plan", "plan-jaw", "sample", "smooth", "plan-cloud", "quality", "view",
            "label", "simulate"]

# An option line of --help: two spaces, the flag, perhaps its value, then at least two spaces
# before its text (the column). Wrapped text is joined by single spaces, so a note line that
# starts with a flag's name ("  --planner plan or ...") is not one.
HELP_OPTION = re.compile(r"^  (--[\w-]+)(?: \S+)?  ")
# A section title of --help: "The planner:" from the first column.
HELP_TITLE = re.compile(r"^(\S.*):$")
# A command line of `trigrasp --help`: "  plan          plan a force-closure grasp ...".
HELP_COMMAND = re.compile(r"^  ([a-z][\w-]*)  ")
# An option row of docs/cli.md: "| `--mu X` | ...".
DOC_OPTION = re.compile(r"^\|\s*`(--[\w-]+)")


def help_sections(text):
    """{option: its section's title} of a --help text."""
    sections, title = {}, None
    for line in text.splitlines():
        if HELP_TITLE.match(line):
            title = HELP_TITLE.match(line).group(1)
        elif HELP_OPTION.match(line):
            sections[HELP_OPTION.match(line).group(1)] = title
    return sections


# The section titles of the Python module's docstrings: those of the commands' --help.
DOCSTRING_TITLES = {"The grasps", "The grasp model", "The planner", "The paper's readings",
                    "The jaw", "Robust quality", "Episodes and output", "The evaluation"}
# A keyword line of a docstring: four spaces, one keyword or several ("mu, cone_edges, ..."),
# then two spaces before its text or the end of the line.
DOCSTRING_KEYWORDS = re.compile(r"^    (\w+(?:, \w+)*)(?:\s{2,}|$)")


def docstring_sections(doc):
    """{keyword: its section's title} of a Python docstring (None before the first title; an
    unindented line that is not a title ends a section)."""
    sections, title = {}, None
    for line in doc.splitlines():
        if line and not line.startswith(" "):
            title = line if line in DOCSTRING_TITLES else None
        elif DOCSTRING_KEYWORDS.match(line):
            for keyword in DOCSTRING_KEYWORDS.match(line).group(1).split(", "):
                sections[keyword] = title
    return sections


def signature_keywords(function):
    """The keywords of a pybind11 function's signature, the first line of its docstring."""
    return re.findall(r"(\w+): ", function.__doc__.splitlines()[0])


def keyword_of(flag):
    """The Python keyword of a command-line flag (--no-prune is prune=False)."""
    return "prune" if flag == "--no-prune" else flag[2:].replace("-", "_")


def doc_commands():
    """{command: {option: section}} of docs/cli.md: a "## trigrasp NAME" heading starts a
    command ("## trigrasp" alone the command list), "### TITLE" a section of its options."""
    commands, command, title = {}, None, None
    with open(DOC, encoding="utf-8") as f:
        for line in f:
            line = line.rstrip("\n")
            if line.startswith("## "):
                words = line[3:].split()
                command = None
                if words and words[0] == "trigrasp":
                    command = words[1] if len(words) > 1 else ""
                    commands[command] = {}
                title = None
            elif line.startswith("### "):
                title = line[4:].strip()
            elif command is not None and DOC_OPTION.match(line):
                option = DOC_OPTION.match(line).group(1)
                assert option not in commands[command], (
                    f"docs/cli.md lists trigrasp {command} {option} twice")
                commands[command][option] = title
    return commands


def command_help(command):
    p = subprocess.run([cli_path(), command, "--help"], capture_output=True, text=True)
    if p.returncode == 2 and "not built" in p.stderr:
        pytest.skip(f"trigrasp {command} is not built here: {p.stderr.strip()}")
    assert p.returncode == 0, p.stderr
    return p.stdout


def compare(command, in_help, in_doc):
    """The differences, one message each, naming the option."""
    messages = []
    for option, section in in_help.items():
        if option not in in_doc:
            messages.append(f"docs/cli.md does not list `trigrasp {command} {option}`, which "
                            f"its --help lists under '{section}'")
        elif in_doc[option] != section:
            messages.append(f"`trigrasp {command} {option}` is under '{in_doc[option]}' in "
                            f"docs/cli.md and under '{section}' in its --help")
    for option in in_doc:
        if option not in in_help:
            messages.append(f"docs/cli.md lists `trigrasp {command} {option}`, which its --help "
                            f"does not")
    return messages


@pytest.mark.parametrize("command", COMMANDS)
def test_the_doc_lists_the_options_of_the_commands_help(command):
    documented = doc_commands()
    assert command in documented, f"docs/cli.md has no section '## trigrasp {command}'"
    in_help = help_sections(command_help(command))
    if command != "info":
        assert in_help, f"no option found in trigrasp {command} --help"
    messages = compare(command, in_help, documented[command])
    assert not messages, "\n".join(messages)


def test_the_doc_has_a_section_for_every_command_of_trigrasp_help():
    p = subprocess.run([cli_path(), "--help"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    listed = {m.group(1) for m in map(HELP_COMMAND.match, p.stdout.splitlines()) if m}
    assert listed == set(COMMANDS)
    documented = set(doc_commands()) - {""}
    assert documented == listed, (
        f"trigrasp --help lists {sorted(listed - documented)} without a section in docs/cli.md; "
        f"docs/cli.md documents {sorted(documented - listed)}, which trigrasp --help does not list")
    assert doc_commands()[""] == {}  # `trigrasp` itself takes no options but --help


# The parsers and the comparison themselves, on texts with a known answer: a missing line on
# either side is found and named.
def test_a_missing_option_is_named_on_either_side():
    text = ("usage: trigrasp x\n\nThe planner:\n  A note that mentions\n  --planner plan in text.\n"
            "  --fingers N             contacts n\n  --polish                polish\n"
            "                          a continuation line\n\nEpisodes and output:\n"
            "  --out FILE              write\n")
    in_help = help_sections(text)
    assert in_help == {"--fingers": "The planner", "--polish": "The planner",
                       "--out": "Episodes and output"}
    in_doc = {"--fingers": "The planner", "--out": "The planner", "--seed": "The planner"}
    assert compare("x", in_help, in_doc) == [
        "docs/cli.md does not list `trigrasp x --polish`, which its --help lists under "
        "'The planner'",
        "`trigrasp x --out` is under 'The planner' in docs/cli.md and under 'Episodes and "
        "output' in its --help",
        "docs/cli.md lists `trigrasp x --seed`, which its --help does not",
    ]


def test_a_docstrings_keywords_and_their_sections():
    doc = ("plan(mesh: Mesh, *, mu: float = 0.5, polish_hops: int = 1) -> object\n\nProse.\n\n"
           "    mesh           a Mesh\n\nThe grasp model\n    mu, cone_edges\n"
           "                   as in plan()\n\nThe paper's readings\n"
           "    These switches exist to reproduce the paper's alternatives.\n"
           "    convergence    \"rounds\" or \"literal\"\n\nRaises ValueError.\n"
           "    not_a_keyword  after the sections end\n")
    assert docstring_sections(doc) == {
        "mesh": None, "mu": "The grasp model", "cone_edges": "The grasp model",
        "convergence": "The paper's readings", "not_a_keyword": None}
    assert re.findall(r"(\w+): ", doc.splitlines()[0]) == ["mesh", "mu", "polish_hops"]
    assert keyword_of("--no-prune") == "prune" and keyword_of("--cone-edges") == "cone_edges"
