"""Located merging of YAML subtrees: a phase's block over the top-level defaults.

The merged :class:`Tree` keeps, for every value, the (line, column) of the file text it came from
and an ``origin`` entry naming the key path where it was written: a value of the phase's own
block is ``phases.stance.dynamics.x``, an inherited one ``dynamics.x (in phase stance)``.

Rules (:func:`merge_over`): mappings merge key by key; a phase value of ``null`` removes an
inherited entry (``mechanics: {constraints: {left_foot: null}}`` releases a contact); any other
value (scalar, list, or a mapping over a non-mapping) replaces the inherited one.
"""
from __future__ import annotations

from .yamlio import Tree, View, _dotted


class Merger:
    """Builds the data, marks and origin of one merged tree from parts of ``tree``."""

    def __init__(self, tree: Tree, own_note: str, inherited_note: str):
        self.tree, self.own_note, self.inherited_note = tree, own_note, inherited_note
        self.marks: dict = {}
        self.origin: dict = {}

    def _locate(self, source: tuple, merged: tuple, note: str):
        p = source
        while p not in self.tree.marks and p:
            p = p[:-1]
        self.marks[merged] = self.tree.marks.get(p, (None, None))
        self.origin[merged] = (source, note)

    def copy(self, value, source: tuple, merged: tuple, own: bool):
        """A fresh copy of the value at ``source`` placed at ``merged``."""
        self._locate(source, merged, self.own_note if own else self.inherited_note)
        if isinstance(value, dict):
            return {k: self.copy(v, source + (k,), merged + (k,), own) for k, v in value.items()}
        if isinstance(value, list):
            return [self.copy(v, source + (i,), merged + (i,), own) for i, v in enumerate(value)]
        return value

    def merge_over(self, base: dict, base_path: tuple, over: dict, over_path: tuple,
                   merged: tuple) -> dict:
        """``over`` (the phase's mapping) merged over ``base`` (the inherited mapping)."""
        self._locate(over_path, merged, self.own_note)
        out: dict = {}
        for k, bv in base.items():
            if k not in over:
                out[k] = self.copy(bv, base_path + (k,), merged + (k,), False)
                continue
            ov = over[k]
            if ov is None:           # null removes the inherited entry
                continue
            if isinstance(bv, dict) and isinstance(ov, dict):
                out[k] = self.merge_over(bv, base_path + (k,), ov, over_path + (k,),
                                         merged + (k,))
            else:
                out[k] = self.copy(ov, over_path + (k,), merged + (k,), True)
        for k, ov in over.items():
            if k not in base:
                out[k] = self.copy(ov, over_path + (k,), merged + (k,), True)
        return out

    def tree_of(self, data: dict) -> Tree:
        """The merged :class:`Tree`; Unicode-renamed keys are known under their new key paths
        too, so a same-name-after-NFKC message shows the spellings as written."""
        out = Tree(self.tree.file, data, self.marks, {}, self.origin)
        for path, (source, _) in self.origin.items():
            raw = self.tree.renamed.get(_dotted(source))
            if raw is not None:
                out.renamed[View(out, path).key] = raw
        return out
