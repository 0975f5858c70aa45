#!/usr/bin/env python3
"""Provisional articulatory targets of the fala viseme models (data/visemes/*.toml).

The paper's measured targets are in De Martino's thesis, which fala does not
have. Until a later issue measures them, each viseme is described by a few
articulatory parameters chosen from phonetic knowledge and published lip and
jaw kinematics (sources in cdv.toml [sources]); this script turns them into
the 12-D target (P1..P4 x, y, z, millimetres, displacement from the
closed-mouth rest posture, head frame: x speaker's left +, y up, z forward +)
with a simple kinematic model, and prints the TOML `target = [...]` lines.
It also prints the context-independent (civ) targets as context-weighted
means of the cdv ones. Run: python3 data/visemes/provisional_targets.py

Parameters per viseme (all mm):
  J    chin (P4) lowering by jaw opening
  p1y  upper-lip (P1) vertical displacement
  A    lip aperture change P1y - P3y (0 = lips touching, rest gap is 0)
  W    mouth-corner (P2) lateral displacement (+ spreading, - rounding)
  cz   mouth-corner forward displacement
  z1   upper-lip protrusion
  z3   lower-lip protrusion of the lip itself (added to the jaw's effect)
Kinematic model (mandible rotating about the TMJ, about 90 mm behind and
70 mm above the chin, with forward condylar translation):
  P4 = (0, -J, -0.35 J)
  P3 = (0, p1y - A, -0.2 J + z3)      # the lower lip rides on the jaw
  P1 = (0, p1y, z1)
  P2 = (W, 0.4 (P1y + P3y) + 0.1 max(W, 0), cz)   # corners follow the lips halfway;
                                                   # spreading lifts them slightly
"""

# name: (J, p1y, A, W, cz, z1, z3)
PARAMS = {
    "rest": (0, 0, 0, 0, 0, 0, 0),
    # bilabial closure: A = 0 (P1 meets P3), jaw slightly open
    "p1": (3.0, -1.0, 0.0, 0.0, 0.0, 0.5, 0.8),
    "p2": (2.5, -0.8, 0.0, -4.0, 2.5, 3.5, 3.0),
    # labiodental: lower lip up and back under the upper incisors, upper lip raised
    "f1": (2.0, 1.5, 0.5, 1.0, -0.5, 0.5, -3.0),
    "f2": (2.0, 1.5, 0.5, -3.5, 2.0, 2.5, -1.5),
    "t1": (3.0, 0.5, 4.0, -1.0, 0.5, 1.0, 0.5),
    "t2": (6.0, 1.0, 7.0, -0.5, 0.0, 0.0, 0.0),
    # sibilants: highest jaw (teeth nearly closed)
    "s1": (1.5, 1.0, 3.0, 3.0, -1.0, 0.0, 0.0),
    "s2": (1.5, 0.8, 2.5, -3.5, 2.0, 3.0, 2.5),
    "l1": (4.0, 0.5, 5.0, 0.5, 0.0, 0.5, 0.5),
    "l2": (7.0, 1.0, 8.0, -0.5, 0.0, 0.0, 0.0),
    "l3": (4.0, 0.5, 3.5, -5.0, 3.0, 4.0, 3.5),
    "l4": (3.5, 0.5, 4.0, -3.0, 1.5, 2.5, 2.0),
    # postalveolar: both lips protruded and flared
    "ʃ1": (2.0, 1.5, 4.0, -2.0, 2.0, 3.0, 3.0),
    "ʃ2": (2.0, 1.0, 3.0, -4.5, 3.0, 5.0, 4.5),
    "ʎ1": (3.0, 0.5, 3.5, 2.0, -0.5, 0.0, 0.0),
    "ʎ2": (3.0, 0.5, 3.0, -3.5, 2.0, 3.0, 2.5),
    "ʎ3": (3.5, 0.5, 3.5, -2.0, 1.0, 1.5, 1.5),
    # velar: jaw lower and more vowel-dependent than coronals
    "k1": (4.0, 0.5, 5.0, 1.0, 0.0, 0.0, 0.0),
    "k2": (8.0, 1.0, 9.0, -0.5, 0.0, 0.0, 0.0),
    "k3": (4.0, 0.5, 4.0, -4.0, 2.0, 3.0, 2.5),
    "r1": (5.0, 0.5, 6.0, 0.5, 0.0, 0.0, 0.0),
    "r2": (4.0, 0.5, 4.5, -4.0, 2.0, 3.0, 2.5),
    # vowels
    "i1": (3.0, 1.0, 5.0, 4.0, -1.5, -0.5, -0.5),
    "i2": (2.0, 0.8, 3.5, 2.0, -0.5, 0.5, 0.5),
    "a": (10.0, 1.5, 13.0, -0.5, -0.5, 0.0, 0.0),
    "u": (3.0, 0.5, 4.0, -6.0, 4.0, 5.0, 4.5),
    "ɪ": (2.5, 0.5, 4.0, 2.5, -1.0, -0.3, -0.3),
    "ɐ": (6.0, 1.0, 7.5, 0.0, 0.0, 0.0, 0.0),
    "ʊ": (2.5, 0.5, 3.5, -3.5, 2.5, 3.0, 2.5),
}

# cdv visemes per civ viseme with their weights (number of corpus contexts each
# covers in Table I; for <i>: i1 in 24 of the 30 corpus logatomes with V1 = i, i2 in 6).
CIV = {
    "p": {"p1": 9, "p2": 3},
    "f": {"f1": 7, "f2": 5},
    "t": {"t1": 10, "t2": 2},
    "s": {"s1": 6, "s2": 6},
    "l": {"l1": 5, "l2": 4, "l3": 1, "l4": 2},
    "ʃ": {"ʃ1": 10, "ʃ2": 2},
    "ʎ": {"ʎ1": 6, "ʎ2": 3, "ʎ3": 3},
    "k": {"k1": 6, "k2": 2, "k3": 4},
    "r": {"r1": 7, "r2": 5},
    "i": {"i1": 24, "i2": 6},
    "a": {"a": 1}, "u": {"u": 1}, "ɪ": {"ɪ": 1}, "ɐ": {"ɐ": 1}, "ʊ": {"ʊ": 1},
    "rest": {"rest": 1},
}


def target(name):
    J, p1y, A, W, cz, z1, z3 = PARAMS[name]
    p3y = p1y - A
    p2y = 0.4 * (p1y + p3y) + 0.1 * max(W, 0.0)
    return [0.0, p1y, z1, W, p2y, cz, 0.0, p3y, -0.2 * J + z3, 0.0, -J, -0.35 * J]


def fmt(v):
    return "[" + ", ".join(f"{x:.2f}".replace("-0.00", "0.00") for x in v) + "]"


if __name__ == "__main__":
    print("# cdv")
    for n in PARAMS:
        print(f"{n:5s} target = {fmt(target(n))}")
    print("# civ (context-weighted means)")
    for n, parts in CIV.items():
        total = sum(parts.values())
        mean = [sum(w * target(v)[k] for v, w in parts.items()) / total for k in range(12)]
        print(f"{n:5s} target = {fmt(mean)}")
