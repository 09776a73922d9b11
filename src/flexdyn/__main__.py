"""``python -m flexdyn`` runs the command line."""

from flexdyn.app.cli import main

raise SystemExit(main())
