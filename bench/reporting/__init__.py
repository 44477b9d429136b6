"""The pieces bench/report.py joins into bench/REPORT.md: one module per group of sections,
the targets and the paper's numbers as TOML beside them, their prose in prose/*.md."""
