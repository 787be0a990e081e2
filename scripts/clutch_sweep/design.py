"""The design of a sweep: which start values each simulation gets.

--grid items (linspace or listed values, full factorial), --random items (a seeded Monte Carlo
sample) and --set expressions, evaluated without eval(), checked against the FMU's parameters
and inputs and typed as the FMU declares them; build_design makes the table, a row per run.
"""

import ast
import difflib
import itertools
import math
import operator
import re
import textwrap

import numpy as np
import pandas as pd

from units import RAD_PER_DEG, RAD_S_PER_RPM

from . import SweepError

# Names an expression may use besides the parameters.
CONSTANTS = {"pi": math.pi, "rpm": RAD_S_PER_RPM, "deg": RAD_PER_DEG}


_OPERATORS = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
    ast.Pow: operator.pow,
    ast.USub: operator.neg,
    ast.UAdd: operator.pos,
}


def evaluate(text, names, context):
    """Value of the arithmetic expression `text` (numbers, + - * / **, parentheses and the
    names in `names`, whose values may be numpy arrays: then the result is one too). Errors
    start with `context`, the option the expression came from.

    Parsed with ast instead of eval() so that a command line can never run code."""

    def value(node):
        if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)):
            return node.value
        if isinstance(node, ast.Name):
            if node.id not in names:
                guess = difflib.get_close_matches(node.id, names, n=3)
                hint = f"; did you mean {' or '.join(guess)}?" if guess else ""
                raise SweepError(f"{context}: unknown name {node.id!r}{hint}")
            return names[node.id]
        if isinstance(node, ast.BinOp) and type(node.op) in _OPERATORS:
            return _OPERATORS[type(node.op)](value(node.left), value(node.right))
        if isinstance(node, ast.UnaryOp) and type(node.op) in _OPERATORS:
            return _OPERATORS[type(node.op)](value(node.operand))
        raise SweepError(f"{context}: {text!r} has more than numbers, names, + - * / ** and parentheses")

    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError:
        raise SweepError(f"{context}: {text!r} is not an arithmetic expression") from None
    return value(tree.body)


def split_assignment(spec, option, form):
    """'NAME=VALUE' -> (NAME, VALUE), or a SweepError that shows the expected `form`."""
    name, sep, value = spec.partition("=")
    if not sep or not name.strip() or not value.strip():
        raise SweepError(f"{option} {spec!r}: expected {form}")
    return name.strip(), value.strip()


def grid_values(spec):
    """(name, values) of a --grid item: NAME=START:STOP:COUNT (linspace) or NAME=V1,V2,..."""
    form = "NAME=START:STOP:COUNT or NAME=V1,V2,..."
    name, text = split_assignment(spec, "--grid", form)
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise SweepError(f"--grid {spec!r}: expected {form}")
        start, stop, count = (evaluate(p, CONSTANTS, f"--grid {spec!r}") for p in parts)
        if count != int(count) or count < 1:
            raise SweepError(f"--grid {spec!r}: COUNT must be a positive integer, not {parts[2]!r}")
        return name, np.linspace(start, stop, int(count))
    return name, np.array([evaluate(v, CONSTANTS, f"--grid {spec!r}") for v in text.split(",")], dtype=float)


def random_values(spec, samples, rng):
    """(name, `samples` draws) of a --random item NAME=DIST (see the module docstring)."""
    form = ("NAME=LOW:HIGH, NAME=uniform:LOW:HIGH, NAME=loguniform:LOW:HIGH, NAME=normal:MEAN:SD "
            "or NAME=choice:V1,V2,...")
    name, text = split_assignment(spec, "--random", form)
    kind, _, rest = text.partition(":")
    if kind == "choice":
        values = [evaluate(v, CONSTANTS, f"--random {spec!r}") for v in rest.split(",")]
        return name, rng.choice(np.array(values, dtype=float), size=samples)
    if kind not in ("uniform", "loguniform", "normal"):
        kind, rest = "uniform", text
    parts = rest.split(":")
    if len(parts) != 2:
        raise SweepError(f"--random {spec!r}: expected {form}")
    a, b = (evaluate(p, CONSTANTS, f"--random {spec!r}") for p in parts)
    if kind == "uniform":
        return name, rng.uniform(a, b, size=samples)
    if kind == "normal":
        return name, rng.normal(a, b, size=samples)
    if not 0 < a < b:
        raise SweepError(f"--random {spec!r}: loguniform needs 0 < LOW < HIGH")
    return name, np.exp(rng.uniform(math.log(a), math.log(b), size=samples))


def settable_variables(model_description):
    """{name: variable} of what a sweep may set: parameters and inputs that are not String."""
    return {
        v.name: v
        for v in model_description.modelVariables
        if v.causality in ("parameter", "input") and v.type != "String"
    }


def compact_names(names):
    """Names with array elements folded, 'w_vector[1]' ... 'w_vector[10]' -> 'w_vector[1..10]'."""
    folded, arrays = [], {}
    for name in names:
        match = re.fullmatch(r"(.+)\[([\d,]+)\]", name)
        if not match:
            folded.append(name)
            continue
        base, index = match.group(1), [int(i) for i in match.group(2).split(",")]
        if base not in arrays:
            arrays[base] = index
            folded.append(base)
        arrays[base] = [max(a, b) for a, b in zip(arrays[base], index)]
    return [f"{n}[{','.join(f'1..{m}' for m in arrays[n])}]" if n in arrays else n for n in folded]


def unknown_name_error(name, variables, fmu_name):
    guess = difflib.get_close_matches(name, variables, n=3)
    hint = f" (did you mean {' or '.join(guess)}?)" if guess else ""
    inputs = [n for n, v in variables.items() if v.causality == "input"]
    parameters = [n for n, v in variables.items() if v.causality == "parameter"]
    listing = [("inputs (held at the value set): ", inputs), ("parameters: ", compact_names(parameters))]
    lines = [textwrap.fill(", ".join(names), width=100, initial_indent="  " + title, subsequent_indent="    ")
             for title, names in listing]
    return SweepError(f"{fmu_name} has no parameter or input {name!r}{hint}.\n" + "\n".join(lines))


def start_value(variable):
    """A variable's default start value as a number (None if it has none)."""
    if variable.start is None:
        return None
    if variable.type == "Boolean":
        return float(variable.start in (True, "true", "1", 1))
    return float(variable.start)


def typed_column(name, values, variable):
    """`values` as the column the FMU's type of `name` asks for, or a SweepError."""
    values = np.asarray(values, dtype=float)
    if variable.type == "Real":
        return values
    if variable.type == "Boolean":
        if not np.all((values == 0) | (values == 1)):
            raise SweepError(f"{name} is a Boolean variable: give 0 or 1")
        return values.astype(bool)
    if not np.all(values == np.round(values)):
        raise SweepError(f"{name} is an {variable.type} variable and takes integral values only (e.g. {name}=1,2)")
    return values.astype(np.int64)


def build_design(model_description, fmu_name, grid=(), random=(), samples=None, seed=None, sets=()):
    """(design, swept): the table of start values, one row per simulation (`run`, then the swept
    and the set parameters in the order given), and the names of the swept parameters.
    `grid` and `random` are lists of --grid / --random items, `sets` of --set items (see the
    module docstring)."""
    if grid and random:
        raise SweepError("give either --grid or --samples with --random, not both")
    if random and not samples:
        raise SweepError("--random needs --samples N")
    if samples is not None and not random:
        raise SweepError("--samples needs at least one --random NAME=DIST")
    if not grid and not random:
        raise SweepError("nothing to sweep: give --grid NAME=START:STOP:COUNT ... "
                         "or --samples N --random NAME=DIST ...")

    if grid:
        axes = [grid_values(spec) for spec in grid]
        combos = list(itertools.product(*(values for _, values in axes)))
        pairs = [(name, np.array([c[i] for c in combos])) for i, (name, _) in enumerate(axes)]
    else:
        # One generator drawn parameter by parameter: the same seed gives the same design.
        rng = np.random.default_rng(seed)
        pairs = [random_values(spec, samples, rng) for spec in random]
    fixed = [split_assignment(spec, "--set", "NAME=EXPR") for spec in sets]

    variables = settable_variables(model_description)
    names = [name for name, _ in pairs] + [name for name, _ in fixed]
    for name in names:
        if name not in variables:
            raise unknown_name_error(name, variables, fmu_name)
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise SweepError(f"set more than once: {', '.join(repeated)}")
    swept = dict(pairs)

    # Expressions see the FMU's defaults (only names that are identifiers can be written),
    # overridden by the swept columns and then by each --set as it is evaluated.
    scope = {n: start_value(v) for n, v in variables.items() if n.isidentifier() and start_value(v) is not None}
    scope.update(CONSTANTS)
    scope.update(swept)
    rows = len(next(iter(swept.values())))
    columns = {"run": np.arange(rows)}
    for name, values in swept.items():
        columns[name] = typed_column(name, values, variables[name])
    for name, text in fixed:
        scope[name] = np.broadcast_to(evaluate(text, scope, f"--set {name}={text}"), (rows,))
        columns[name] = typed_column(name, scope[name], variables[name])
    return pd.DataFrame(columns), list(swept)
