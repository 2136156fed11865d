"""AND/OR graph: the paper's 8 sequences, exact counts, brute force, labels, best."""

from __future__ import annotations

import math
import random
from collections.abc import Iterator
from itertools import combinations

import networkx as nx
import pytest
from sequence_fixtures import PAPER

from fcm.loaders import load_design
from planning.liaison import DisconnectedGraph, liaison_graph
from planning.sequences import AndOrGraph, NoSequence

PAPER_SEQUENCES = ["ABDC", "BADC", "CABD", "CBAD", "BCEA", "CBEA", "ABCE", "ACBE"]


def chain(n: int) -> nx.Graph:
    return nx.path_graph([chr(65 + i) for i in range(n)])


def test_chain_of_three_gives_the_papers_sequences_in_its_order() -> None:
    g = AndOrGraph(chain(3))
    assert g.count() == 8
    assert [s.notation for s in g.iter_sequences()] == PAPER_SEQUENCES
    assert g.labels()[g.mask_of({"A", "B"})] == "D" and g.labels()[g.mask_of({"B", "C"})] == "E"


def test_joins_of_a_sequence() -> None:
    seqs = {s.notation: s for s in AndOrGraph(chain(3)).iter_sequences()}
    cabd = seqs["CABD"]
    assert [(j.label, j.base, j.moving, j.parts) for j in cabd.joins] == [
        ("D", "A", "B", ["A", "B"]), ("F", "C", "D", ["A", "B", "C"])]
    assert cabd.root.label == "F"


def test_paper_example_design() -> None:
    path = PAPER / "design_v1.json"
    if not path.is_file():
        pytest.skip(f"{path} not written yet")
    design = load_design(path)
    g = AndOrGraph(liaison_graph(design))
    assert [s.notation for s in g.iter_sequences()] == PAPER_SEQUENCES
    joints = {j.id for j in design.joints}
    for seq in g.iter_sequences():
        assert all(len(j.joints) >= 1 and set(j.joints) <= joints for j in seq.joins)


def test_chain_counts() -> None:
    assert AndOrGraph(chain(10)).count() == 2_489_344
    # the chain count satisfies c(n) = 2 * sum_{k=1}^{n-1} c(k) c(n-k)
    c = [0, 1]
    for n in range(2, 21):
        c.append(2 * sum(c[k] * c[n - k] for k in range(1, n)))
    assert AndOrGraph(chain(20)).count() == c[20]


def brute_force(g: nx.Graph, parts: frozenset[str]) -> Iterator[object]:
    """Every ordered binary assembly tree of `parts`, without memo, from first principles."""
    if len(parts) == 1:
        yield next(iter(parts))
        return
    items = sorted(parts)
    for k in range(1, len(items)):
        for base in combinations(items, k):
            b = frozenset(base)
            m = parts - b
            if nx.is_connected(g.subgraph(b)) and nx.is_connected(g.subgraph(m)):
                for tb in brute_force(g, b):
                    for tm in brute_force(g, m):
                        yield (tb, tm)


def random_connected(n: int, rng: random.Random) -> nx.Graph:
    while True:
        g = nx.gnp_random_graph(n, rng.uniform(0.25, 0.7), seed=rng.randrange(1 << 30))
        if nx.is_connected(g):
            return nx.relabel_nodes(g, {i: chr(65 + i) for i in range(n)})


@pytest.mark.parametrize("n", [2, 3, 4, 5, 6, 7])
def test_count_matches_brute_force_on_random_graphs(n: int) -> None:
    rng = random.Random(n)
    for _ in range(4 if n < 7 else 2):
        g = random_connected(n, rng)
        trees = list(brute_force(g, frozenset(g.nodes)))
        ao = AndOrGraph(g)
        assert ao.count() == len(trees)
        if len(trees) <= 5000:
            notations = [s.notation for s in ao.iter_sequences()]
            assert len(notations) == len(set(notations)) == len(trees)


def test_enumeration_is_lazy_and_stable() -> None:
    # 12 parts have 1.2e9 sequences: taking the first few must not enumerate them
    a, b = AndOrGraph(chain(12)).iter_sequences(), AndOrGraph(chain(12)).iter_sequences()
    first = [next(a).notation for _ in range(5)]
    assert first == [next(b).notation for _ in range(5)]
    assert len(set(first)) == 5


def test_multi_character_ids_are_space_separated() -> None:
    g = nx.path_graph(["P1", "P2", "P3"])
    notations = [s.notation for s in AndOrGraph(g).iter_sequences()]
    assert notations[0] == "P1 P2 S1 P3"
    assert len(notations) == 8


def test_labels_skip_part_ids() -> None:
    g = nx.path_graph(["A", "B", "D"])
    labels = set(AndOrGraph(g).labels().values())
    assert labels == {"E", "F", "G"}


def test_best_under_cost_and_forbidden_joins() -> None:
    g = AndOrGraph(chain(6))
    # prefer joins that add one part at a time, onto the base containing A
    def cost(base: frozenset[str], moving: frozenset[str]) -> float:
        return 1.0 if len(moving) == 1 and "A" in base else 10.0
    best = g.best(cost)
    assert best.notation.startswith("AB")
    assert [j.moving for j in best.joins] == ["B", "C", "D", "E", "F"]
    with pytest.raises(NoSequence):
        g.best(lambda b, m: math.inf)


def test_feasible_only_skips_without_enumerating() -> None:
    g = AndOrGraph(chain(3))

    class R:
        def __init__(self, ok: bool) -> None:
            self.feasible, self.direction, self.blocked = ok, None, [] if ok else ["blocked"]

    def check(base: frozenset[str], moving: frozenset[str]) -> R:
        return R(not (moving == {"A"} and base == {"B", "C"}))
    assert [s.notation for s in g.iter_sequences(check, feasible_only=True)] == [
        n for n in PAPER_SEQUENCES if n not in ("BCEA", "CBEA")]
    flags = {s.notation: s.feasible for s in g.iter_sequences(check)}
    assert flags["BCEA"] is False and flags["ABDC"] is True
    assert g.count_feasible(lambda b, m: check(g.set_of(b), g.set_of(m)).feasible) == 6


def test_disconnected_graph_is_rejected() -> None:
    g = nx.Graph()
    g.add_nodes_from("ABC")
    g.add_edge("A", "B")
    with pytest.raises(DisconnectedGraph):
        AndOrGraph(g)
