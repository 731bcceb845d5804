"""The scenario text (YAML) of a uamc file -> the few numbers the plots need.

A small reader of the YAML subset uamc writes (block maps and sequences, flow lists and
maps, scalars), so that the analysis needs no YAML package; and ScenarioFacts, the vehicle's
total mass and true a = 1/m read from it. Split from uamc_io.py, which re-exports it.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import List, Optional

def _scalar(tok: str):
    s = tok.strip()
    if not s:
        return None
    if (s[0] == s[-1]) and s[0] in "'\"" and len(s) >= 2:
        return s[1:-1]
    low = s.lower()
    if low in ("true", "yes", "on"):
        return True
    if low in ("false", "no", "off"):
        return False
    if low in ("null", "~"):
        return None
    if low in (".inf", "+.inf"):
        return float("inf")
    if low == "-.inf":
        return float("-inf")
    if low == ".nan":
        return float("nan")
    try:
        return int(s)
    except ValueError:
        pass
    try:
        return float(s)
    except ValueError:
        return s


def _flow(s: str):
    """Parse a YAML flow collection ([..] / {..}) or scalar, recursively (no anchors)."""
    pos = 0

    def skip():
        nonlocal pos
        while pos < len(s) and s[pos] in " \t":
            pos += 1

    def value():
        nonlocal pos
        skip()
        if pos < len(s) and s[pos] == "[":
            pos += 1
            out = []
            skip()
            if pos < len(s) and s[pos] == "]":
                pos += 1
                return out
            while pos < len(s):
                out.append(value())
                skip()
                if pos < len(s) and s[pos] == ",":
                    pos += 1
                    continue
                if pos < len(s) and s[pos] == "]":
                    pos += 1
                    break
            return out
        if pos < len(s) and s[pos] == "{":
            pos += 1
            out = {}
            skip()
            if pos < len(s) and s[pos] == "}":
                pos += 1
                return out
            while pos < len(s):
                skip()
                start = pos
                while pos < len(s) and s[pos] not in ":,}":
                    pos += 1
                key = s[start:pos].strip().strip("'\"")
                if pos < len(s) and s[pos] == ":":
                    pos += 1
                    out[key] = value()
                else:
                    out[key] = None
                skip()
                if pos < len(s) and s[pos] == ",":
                    pos += 1
                    continue
                if pos < len(s) and s[pos] == "}":
                    pos += 1
                    break
            return out
        if pos < len(s) and s[pos] in "'\"":
            q = s[pos]
            end = s.find(q, pos + 1)
            end = len(s) if end < 0 else end
            tok = s[pos + 1:end]
            pos = end + 1
            return tok
        start = pos
        while pos < len(s) and s[pos] not in ",]}":
            pos += 1
        return _scalar(s[start:pos])

    return value()


def _strip_comment(line: str) -> str:
    out, q = [], None
    for i, ch in enumerate(line):
        if q:
            if ch == q:
                q = None
        elif ch in "'\"":
            q = ch
        elif ch == "#" and (i == 0 or line[i - 1] in " \t"):
            break
        out.append(ch)
    return "".join(out).rstrip()


def parse_simple_yaml(text: str):
    """A small tolerant YAML subset parser: block mappings and sequences by indentation,
    flow collections, scalars and comments. Enough for uamc's resolved scenarios; anything
    it does not understand is skipped rather than raising."""
    lines = []
    for raw in text.splitlines():
        if raw.strip() in ("---", "...") or not raw.strip():
            continue
        line = _strip_comment(raw)
        if not line.strip():
            continue
        indent = len(line) - len(line.lstrip(" "))
        lines.append((indent, line.strip()))

    pos = 0

    def split_kv(content):
        # 'key: value' where key has no ': ' inside quotes
        m = re.match(r"^(\"[^\"]*\"|'[^']*'|[^:\[\]{}]+?)\s*:(?:\s+(.*)|$)", content)
        if not m:
            return None
        return m.group(1).strip().strip("'\""), (m.group(2) or "").strip()

    def block(indent):
        nonlocal pos
        if pos >= len(lines):
            return None
        if lines[pos][1].startswith("- ") or lines[pos][1] == "-":
            return seq(lines[pos][0])
        return mapping(lines[pos][0])

    def mapping(indent, first=None):
        nonlocal pos
        out = {}
        if first is not None:
            k, v = first
            out[k] = v
        while pos < len(lines):
            ind, content = lines[pos]
            if ind < indent or (ind == indent and content.startswith("-")):
                break
            if ind > indent:
                pos += 1  # unexpected deeper line: skip
                continue
            kv = split_kv(content)
            pos += 1
            if kv is None:
                continue
            k, v = kv
            if v == "" or v in ("|", ">", "|-", ">-"):
                if pos < len(lines) and (lines[pos][0] > ind or
                                         (lines[pos][0] == ind and
                                          lines[pos][1].startswith("-"))):
                    if v:
                        texts = []
                        while pos < len(lines) and lines[pos][0] > ind:
                            texts.append(lines[pos][1])
                            pos += 1
                        out[k] = "\n".join(texts)
                    else:
                        out[k] = block(lines[pos][0])
                else:
                    out[k] = None
            else:
                out[k] = _flow(v)
        return out

    def seq(indent):
        nonlocal pos
        out = []
        while pos < len(lines):
            ind, content = lines[pos]
            if ind != indent or not (content.startswith("- ") or content == "-"):
                break
            rest = content[1:].strip()
            pos += 1
            if not rest:
                out.append(block(lines[pos][0]) if pos < len(lines) and
                           lines[pos][0] > indent else None)
                continue
            kv = split_kv(rest) if not rest.startswith(("[", "{")) else None
            if kv is not None:
                k, v = kv
                item_indent = indent + 2 + (len(rest) - len(rest.lstrip()))
                if v == "":
                    val = block(lines[pos][0]) if pos < len(lines) and \
                        lines[pos][0] > item_indent else None
                else:
                    val = _flow(v)
                out.append(mapping(item_indent, first=(k, val)))
            else:
                out.append(_flow(rest))
        return out

    try:
        return block(0) if lines else {}
    except Exception:  # pragma: no cover - tolerant by design
        return {}


def load_yaml_text(text: str):
    """YAML text -> Python; uses python3-yaml when installed, else :func:`parse_simple_yaml`."""
    if not text:
        return {}
    try:
        import yaml  # optional
        try:
            out = yaml.safe_load(text)
            return out if out is not None else {}
        except Exception:
            pass
    except ImportError:
        pass
    return parse_simple_yaml(text)


def _get(d, *keys, default=None):
    for k in keys:
        if isinstance(d, dict) and k in d:
            d = d[k]
        elif isinstance(d, list) and isinstance(k, int) and -len(d) <= k < len(d):
            d = d[k]
        else:
            return default
    return d


@dataclass
class ScenarioFacts:
    name: str = ""
    vehicle_mass: Optional[float] = None
    link_masses: List[float] = field(default_factory=list)
    arm_present: bool = True
    payload_mass: Optional[float] = None
    lump_arm_mass: bool = True
    plant: str = ""

    @property
    def total_mass(self) -> Optional[float]:
        """Vehicle + arm links (without payload), as uamc's total_mass()."""
        if self.vehicle_mass is None:
            return None
        m = self.vehicle_mass
        if self.arm_present and (self.plant != "nominal" or self.lump_arm_mass):
            m += sum(self.link_masses)
        return m

    @property
    def a_true(self) -> Optional[float]:
        m = self.total_mass
        return 1.0 / m if m and m > 0 else None


def scenario_facts(text: str) -> ScenarioFacts:
    """Name, masses and plant kind from a resolved scenario's YAML text (tolerant)."""
    doc = load_yaml_text(text)
    facts = ScenarioFacts()
    if not isinstance(doc, dict):
        return facts
    if "scenario" in doc and isinstance(doc["scenario"], dict) and "vehicle" not in doc:
        doc = doc["scenario"]
    facts.name = str(doc.get("name", "") or "")

    def num(x):
        try:
            return float(x)
        except (TypeError, ValueError):
            return None

    veh = doc.get("vehicle", {}) if isinstance(doc.get("vehicle"), dict) else {}
    facts.vehicle_mass = num(veh.get("mass"))
    arm = veh.get("arm", doc.get("arm", {}))
    if isinstance(arm, dict):
        facts.arm_present = bool(arm.get("present", True))
        links = arm.get("links", [])
        if isinstance(links, dict):  # links: {link1: {...}, ...}
            links = list(links.values())
        if not links:  # uamc's resolved scenarios: arm.link1, arm.link2, arm.link3
            links = [arm[k] for k in sorted(arm) if re.fullmatch(r"link_?\d+", str(k))
                     and isinstance(arm[k], dict)]
        if isinstance(links, list):
            for li in links:
                m = num(li.get("mass")) if isinstance(li, dict) else None
                if m is not None:
                    facts.link_masses.append(m)
    facts.payload_mass = num(_get(doc, "payload", "mass"))
    facts.plant = str(_get(doc, "physics", "plant", default="") or "").lower()
    lump = _get(doc, "physics", "nominal", "lump_arm_mass", default=True)
    facts.lump_arm_mass = bool(lump) if lump is not None else True
    return facts
