"""uamc_analysis: the Python side of uamc (readers of its HDF5 files, statistics, trace
plots, campaign and tuning reports). Run it as ``python3 -m uamc_analysis COMMAND``
(``report``, ``plot``, ``margin``, ``compare``, ``bench``); docs/FORMAT.md describes the
files it reads."""
