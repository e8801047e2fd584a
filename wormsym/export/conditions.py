"""The input conditions every export language carries, from one table of templates.

Each language gets, beside the formulas, ``violation`` (the code of the first input
condition violated, 0 if none), ``feasible`` (violation = 0) and ``attainable`` (feasible
and E_min <= L <= E_max). The conditions, their order and the band are those of
:mod:`wormsym.numeric` (one declared source, :mod:`wormsym.model.labels`); the exports
decide them in floats, numeric in exact arithmetic, so the two can differ only within
rounding of a band's edge. ``SYNTAX`` holds each language's templates (comment mark,
statements of each kind of check, the functions around them); :func:`conditions` is the
one function that writes them. JavaScript carries the conditions as data and checks them
in its runtime (:mod:`wormsym.export.languages`). The documentation texts every language
shares (:func:`domain_text`, :func:`function_doc`) are here too.
"""

from __future__ import annotations

import json
import textwrap
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from string import Template

from wormsym.export.catalog import Formula, catalog
from wormsym.model import labels
from wormsym.model.symbols import CODE_NAME, PARAMETERS

#: the parameters' code names, in the CLI order
PARAMS = [CODE_NAME[s] for s in PARAMETERS]
NINE = ", ".join(PARAMS)

VIOLATION_DOC = (
    "violation: the code of the first violated input condition, 0 if none (STEP 4 "
    "existence conditions, eqn_bound_final_*; codes in the header). Inputs: T, f_bw, "
    "f_fw, f_u, L, T1, u1, v1, Tmin. Valid for any real inputs."
)
FEASIBLE_DOC = (
    "feasible: true (1) where violation(...) = 0, i.e. the formulas are the derived "
    "quantities. Inputs: all nine. Valid for any real inputs."
)
ATTAINABLE_DOC = (
    "attainable: true (1) where the point is feasible and E_min <= L <= E_max "
    "(eqn_excursion_compute_final_L): E(T) = L can be met, so W_T, P_u, p_H, p_I, "
    "lambda_L, P_u_over_floor describe a gait. Inputs: all nine. Valid for any real inputs."
)


def wrap(text: str, width: int = 88) -> list[str]:
    """``text`` in lines of at most ``width`` characters (words and hyphens kept whole)."""
    return textwrap.wrap(text, width, break_on_hyphens=False, break_long_words=False) or [""]


def comment(lines: list[str], mark: str) -> list[str]:
    """Each line as a comment behind ``mark`` (no trailing blanks)."""
    return [f"{mark} {x}".rstrip() for x in lines]


def violation_codes() -> list[tuple[int, str]]:
    """``(code, label)`` of every input condition, in the order the exports check them.

    Code 0 is "no condition violated"; then one code per parameter (it must be finite),
    one per rule of :data:`wormsym.model.labels.CONSTANT_RULES` and one per bound of STEP
    4 (:data:`wormsym.model.labels.GAIT_BOUNDS`, labelled by ``BOUND_LABEL``). The label
    is the start of the message that :mod:`wormsym.numeric` raises for that condition.
    """
    rows = [f"{k} must be finite" for k in PARAMS]
    rows += [name for *_, name in labels.CONSTANT_RULES]
    rows += [labels.BOUND_LABEL[v] for v, *_ in labels.GAIT_BOUNDS]
    return [(0, "feasible: no condition is violated")] + list(enumerate(rows, start=1))


def args_of(name: str) -> list[str]:
    """The code names of the arguments of the catalogue's formula ``name``."""
    return {f.name: f for f in catalog()}[name].arg_names


def domain_text(rst: bool = False, js: bool = False) -> list[str]:
    """The validity domain of the exported functions, as plain lines (for each header).

    With ``js`` the lines describe JavaScript's ``violation(p)``, which returns ``null``
    or an object, where the other languages return a code (0: none).
    With ``rst`` the code table is a reStructuredText literal block (the Python module's
    docstring is part of the API page).
    """
    lines = [
        "Inputs: T, f_bw, f_fw, f_u, L, T1, u1, v1, Tmin (the CLI options; unit masses,",
        "t1 = 0); each function takes the ones its formula depends on, in this order.",
        "Validity domain: a formula is the derived quantity where the inputs satisfy the",
        "existence conditions of STEP 4, i.e. where "
        + ("violation(p) is null (feasible(p)):" if js else "violation(...) = 0 (feasible):"),
        "finite inputs; f_bw > f_fw > 0, T > 0, L > 0, f_u > f_bw (eta > 1,",
        "eqn_bound_final_eta); 0 < T1 < T1_hi (eqn_bound_final_T1), u1_lo <= u1 <= u1_hi",
        "(eqn_bound_final_u), v1_lo <= v1 <= v1_hi (eqn_bound_final_v as derived),",
        "Tmin_lo <= Tmin <= Tmin_hi (eqn_bound_final_Tmin). A closed bound counts as met",
        f"when missed by at most FEAS_REL = {float(labels.FEAS_REL)!r} times the larger "
        "magnitude of the two",
        "sides (the rule of wormsym.numeric, which decides it exactly; these functions",
        "decide it in floating point). Elsewhere the formulas still return numbers that",
        "mean nothing.",
        f"{', '.join(labels.NEED_ATTAINABLE_L)} are for the optimal G with E(T) = L",
        "(STEP 5): they are values of a gait only where also attainable(...) holds,",
        "E_min <= L <= E_max (eqn_excursion_compute_final_L, same band); elsewhere they are",
        "numbers of no gait (P_u can fall below the floor f_fw/T, even below 0).",
    ]
    if js:
        lines += [
            "violation(p) returns null where no condition is violated, else an object",
            "{code, variable, label, lo, hi, open, message} for the first violated one,",
            "whose code is one of:",
        ]
    else:
        lines.append("violation(...) returns the code of the first violated condition (0: none):")
    if rst:
        lines[-1] += ":"
        lines.append("")
    for code, label in violation_codes():
        lines += textwrap.wrap(
            f"{code:2d}  {label}", 80, initial_indent="  ", subsequent_indent="      "
        )
    return lines


def function_doc(f: Formula) -> str:
    """One line: a formula's meaning, paper label, inputs and validity domain."""
    where = "feasible and attainable" if f.name in labels.NEED_ATTAINABLE_L else "feasible"
    args = ", ".join(f.arg_names)
    return f"{f.name}: {f.doc} (paper: {f.label}). Inputs: {args}. Valid where {where}."


@dataclass(frozen=True)
class Syntax:
    """One language's templates of the condition functions (``string.Template``).

    The check statements (``finite``: ``$k``; ``rule``: ``$left $op $right``; ``open``
    and ``closed``: a bound of ``$x`` by ``lo`` and ``hi``; all fail with ``$code``) are
    indented by ``indent``; ``lo`` and ``hi`` are set by ``assign`` (``$name``, ``$value``)
    from calls of the bound formulas (``call`` + name) or ``zero``. The functions
    (``violation`` around ``$checks``, ``feasible``, ``attainable`` and the
    ``declarations`` of a header) take the fields of :func:`conditions`.
    """

    mark: str  #: the comment mark of a documentation line
    indent: str
    finite: str
    rule: str
    open: str
    closed: str
    violation: str
    feasible: str
    attainable: str
    declarations: str = ""
    doc: Callable[[str], str] | None = None  #: a function's documentation (None: comments)
    assign: str = "$name = $value"
    zero: str = "0.0"
    call: str = "wormsym_"
    ne: str = "!="
    int_suffix: str = ""  #: after an integer right side of a rule
    quote: Callable[[str], str] = json.dumps  #: a label as a string literal
    label: str = "    $q,"  #: one line of the table of labels
    rel: Callable[[float], str] = repr


def _fortran_fail(cond: str) -> str:
    return f"if ({cond}) then\n   wormsym_violation = $code\n   return\nend if"


_FORTRAN_INTERFACE = """\
interface
integer function $fn($nine)
implicit none
$decl
end function
end interface"""

#: every language's templates, by the name ``wormsym export --lang`` takes
SYNTAX: dict[str, Syntax] = {
    "c": Syntax(
        mark="//",
        indent="   ",
        finite="if (!isfinite($k)) return $code;",
        rule="if (!($left $op $right)) return $code;",
        open="if ($x <= lo || $x >= hi) return $code;",
        closed="if (wormsym_below_($x, lo) || wormsym_below_(hi, $x)) return $code;",
        assign="$name = $value;",
        zero="0",
        label="      $q,",
        declarations="""\
#define WORMSYM_FEAS_REL $rel
#define WORMSYM_VIOLATION_CODES $ncodes
$doc_violation
int wormsym_violation($sig);
// violation_label: the label of a violation code (the start of wormsym.numeric's
// message), "unknown code" outside 0..WORMSYM_VIOLATION_CODES-1.
const char *wormsym_violation_label(int code);
$doc_feasible
int wormsym_feasible($sig);
$doc_attainable
int wormsym_attainable($sig);""",
        violation="""\
// a < b beyond the band FEAS_REL (relative to the larger magnitude)
static int wormsym_below_(double a, double b) {
   return b - a > WORMSYM_FEAS_REL * fmax(fabs(a), fabs(b));
}
$doc_violation
int wormsym_violation($sig) {
   double lo, hi;
$checks
   return 0;
}
const char *wormsym_violation_label(int code) {
   static const char *const labels[] = {
$labels
   };
   if (code < 0 || code >= WORMSYM_VIOLATION_CODES) return "unknown code";
   return labels[code];
}""",
        feasible="""\
int wormsym_feasible($sig) {
   return wormsym_violation($nine) == 0;
}""",
        attainable="""\
int wormsym_attainable($sig) {
   if (wormsym_violation($nine) != 0) return 0;
   double lo = wormsym_E_min($E_min);
   double hi = wormsym_E_max($E_max);
   return !wormsym_below_(L, lo) && !wormsym_below_(hi, L);
}""",
    ),
    "fortran": Syntax(
        mark="!",
        indent="",
        finite=_fortran_fail(".not. ieee_is_finite($k)"),
        rule=_fortran_fail(".not. ($left $op $right)"),
        open=_fortran_fail("$x <= lo .or. $x >= hi"),
        closed=_fortran_fail(
            "lo - $x > FEAS_REL*max(abs($x), abs(lo)) .or. &\n"
            "    $x - hi > FEAS_REL*max(abs($x), abs(hi))"
        ),
        zero="0.0d0",
        ne="/=",
        int_suffix=".0d0",
        rel=lambda x: f"{x:.0e}".replace("e", "d"),  # 1d-12
        declarations="\n".join(
            _FORTRAN_INTERFACE.replace("$fn", f"wormsym_{name}")
            for name in ("violation", "feasible", "attainable")
        ),
        violation="""\
$doc_violation
integer function wormsym_violation($nine)
use, intrinsic :: ieee_arithmetic, only: ieee_is_finite
implicit none
$decl
REAL*8, external :: $called
REAL*8, parameter :: FEAS_REL = $rel
REAL*8 :: lo, hi
wormsym_violation = 0
$checks
end function""",
        feasible="""\
$doc_feasible
integer function wormsym_feasible($nine)
implicit none
$decl
integer, external :: wormsym_violation
wormsym_feasible = 0
if (wormsym_violation($nine) == 0) wormsym_feasible = 1
end function""",
        attainable="""\
$doc_attainable
integer function wormsym_attainable($nine)
implicit none
$decl
integer, external :: wormsym_violation
REAL*8, external :: wormsym_E_min, wormsym_E_max
REAL*8, parameter :: FEAS_REL = $rel
REAL*8 :: lo, hi
wormsym_attainable = 0
if (wormsym_violation($nine) /= 0) return
lo = wormsym_E_min($E_min)
hi = wormsym_E_max($E_max)
if (lo - L > FEAS_REL*max(abs(L), abs(lo))) return
if (L - hi > FEAS_REL*max(abs(L), abs(hi))) return
wormsym_attainable = 1
end function""",
    ),
    "octave": Syntax(
        mark="  %",
        indent="  ",
        finite="code(code == 0 & ~isfinite($k)) = $code;",
        rule="code(code == 0 & ~($left $op $right)) = $code;",
        open="code(code == 0 & ($x <= lo | $x >= hi)) = $code;",
        closed="code(code == 0 & (below($x, lo) | below(hi, $x))) = $code;",
        assign="$name = $value;",
        zero="0",
        ne="~=",
        quote=lambda s: "'" + s.replace("'", "''") + "'",
        violation="""\
function [code, label] = wormsym_violation($nine)
$doc_violation
  % Element-wise: the inputs are scalars or arrays of one size (broadcasting);
  % label is a string for a scalar code, else a cell array of code's size.
$domain
  FEAS_REL = $rel;
  code = zeros(size($sum));
$broadcast
  below = @(a, b) b - a > FEAS_REL .* max(abs(a), abs(b));
$checks
  labels = {$label_row};
  if isscalar(code)
    label = labels{code + 1};
  else
    label = reshape(labels(code + 1), size(code));
  end
end""",
        feasible="""\
function ok = wormsym_feasible($nine)
$doc_feasible
  ok = wormsym_violation($nine) == 0;
end""",
        attainable="""\
function ok = wormsym_attainable($nine)
$doc_attainable
  FEAS_REL = $rel;
  ok = wormsym_violation($nine) == 0;
  lo = wormsym_E_min($E_min);
  hi = wormsym_E_max($E_max);
  ok = ok & ~(lo - L > FEAS_REL .* max(abs(L), abs(lo))) ...
         & ~(L - hi > FEAS_REL .* max(abs(L), abs(hi)));
end""",
    ),
    "julia": Syntax(
        mark="#",
        doc=lambda text: "\n".join(wrap(text, 86)),
        indent="    ",
        finite="isfinite($k) || return $code",
        rule="$left $op $right || return $code",
        open="($x <= lo || $x >= hi) && return $code",
        closed="(below($x, lo) || below(hi, $x)) && return $code",
        violation='''\
const WORMSYM_FEAS_REL = $rel
const WORMSYM_VIOLATION_LABELS = [
$labels
]

"""
$doc_violation
"""
function wormsym_violation($nine)
    below(a, b) = b - a > WORMSYM_FEAS_REL * max(abs(a), abs(b))
$checks
    return 0
end

"""The label of a violation code (the start of wormsym.numeric's message)."""
function wormsym_violation_label(code)
    return WORMSYM_VIOLATION_LABELS[code + 1]
end''',
        feasible='''
"""
$doc_feasible
"""
function wormsym_feasible($nine)
    return wormsym_violation($nine) == 0
end''',
        attainable='''
"""
$doc_attainable
"""
function wormsym_attainable($nine)
    wormsym_violation($nine) == 0 || return false
    lo = wormsym_E_min($E_min)
    hi = wormsym_E_max($E_max)
    below(a, b) = b - a > WORMSYM_FEAS_REL * max(abs(a), abs(b))
    return !below(L, lo) && !below(hi, L)
end''',
    ),
    "python": Syntax(
        mark="#",
        doc=lambda text: "\n    ".join(wrap(text, 84)),
        indent="        ",
        finite="if not numpy.isfinite($k):\n    return $code",
        rule="if not $left $op $right:\n    return $code",
        open="if $x <= lo or $x >= hi:\n    return $code",
        closed="if _below($x, lo) or _below(hi, $x):\n    return $code",
        call="",
        quote=repr,
        violation='''
#: the band of a closed bound (wormsym.numeric.FEAS_REL)
FEAS_REL = $rel
#: the label of each violation code (the start of wormsym.numeric's message)
VIOLATION_LABELS = (
$labels
)


def _below(a, b):
    """a < b beyond the band FEAS_REL (relative to the larger magnitude)."""
    return b - a > FEAS_REL * max(abs(a), abs(b))


def violation($nine):
    """$doc_violation

    Scalar inputs, decided in floating point; wormsym.numeric.violations decides the
    same rule exactly (they can differ only within rounding of a band's edge)."""
    $nine = (numpy.float64(x) for x in ($nine))
    with numpy.errstate(all="ignore"):
$checks
    return 0''',
        feasible='''

def feasible($nine):
    """$doc_feasible"""
    return violation($nine) == 0''',
        attainable='''

def attainable($nine):
    """$doc_attainable"""
    if violation($nine) != 0:
        return False
    with numpy.errstate(all="ignore"):
        lo = float(E_min($E_min))
        hi = float(E_max($E_max))
    L = float(L)
    return not _below(L, lo) and not _below(hi, L)''',
    ),
}


def _checks(syn: Syntax) -> str:
    """The statements of every check of :func:`violation_codes`, in its order."""
    ops = {">": ">", ">=": ">=", "!=": syn.ne}

    def bound(name: str, formula: str | None) -> str:
        if formula is None:
            return Template(syn.assign).substitute(name=name, value=syn.zero)
        value = f"{syn.call}{formula}({', '.join(args_of(formula))})"
        return Template(syn.assign).substitute(name=name, value=value)

    checks = [(syn.finite, {"k": k}) for k in PARAMS]
    for left, rel, right, _ in labels.CONSTANT_RULES:
        side = right if isinstance(right, str) else f"{right}{syn.int_suffix}"
        checks.append((syn.rule, {"left": left, "op": ops[rel], "right": side}))
    for x, _, lo, hi, is_open in labels.GAIT_BOUNDS:
        test = syn.open if is_open else syn.closed
        checks.append(("\n".join([bound("lo", lo), bound("hi", hi), test]), {"x": x}))
    lines = [Template(t).substitute(f, code=c) for c, (t, f) in enumerate(checks, start=1)]
    return textwrap.indent("\n".join(lines), syn.indent)


@cache
def conditions(lang: str) -> dict[str, str]:
    """The condition functions of ``lang`` (a key of ``SYNTAX``), as texts.

    ``{"violation": ..., "feasible": ..., "attainable": ..., "declarations": ...,
    "functions": ...}``: the three functions (``violation`` with what it needs: constants,
    helpers, the label of each code), their declarations for a header (C, Fortran; empty
    elsewhere) and the three functions in one text, each without a final newline.
    """
    syn = SYNTAX[lang]
    codes = violation_codes()

    def doc(text: str) -> str:
        return syn.doc(text) if syn.doc else "\n".join(comment(wrap(text, 86), syn.mark))

    fields = {
        "nine": NINE,
        "sig": ", ".join(f"double {k}" for k in PARAMS),
        "decl": "\n".join(f"REAL*8, intent(in) :: {k}" for k in PARAMS),
        "sum": " + ".join(PARAMS),
        "broadcast": "\n".join(f"  {k} = {k} + code;" for k in PARAMS),
        "called": ", ".join(
            sorted({f"wormsym_{n}" for _, _, *ends, _ in labels.GAIT_BOUNDS for n in ends if n})
        ),
        "rel": syn.rel(float(labels.FEAS_REL)),
        "ncodes": len(codes),
        "labels": "\n".join(Template(syn.label).substitute(q=syn.quote(s)) for _, s in codes),
        "label_row": ", ".join(syn.quote(s) for _, s in codes),
        "domain": "\n".join(comment(domain_text(), syn.mark)),
        "E_min": ", ".join(args_of("E_min")),
        "E_max": ", ".join(args_of("E_max")),
        "doc_violation": doc(VIOLATION_DOC),
        "doc_feasible": doc(FEASIBLE_DOC),
        "doc_attainable": doc(ATTAINABLE_DOC),
        "checks": _checks(syn),
    }
    parts = ("violation", "feasible", "attainable", "declarations")
    out = {p: Template(getattr(syn, p)).substitute(fields) for p in parts}
    return out | {"functions": "\n".join(out[p] for p in parts[:3])}
