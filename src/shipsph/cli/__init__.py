"""Command-line front end (``shipsph``)."""
