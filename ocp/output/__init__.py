"""Output: result bundles (summary.json, solution.npz), tables, figures, the HTML report."""
