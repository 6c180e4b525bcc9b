from coevo.cli import main

raise SystemExit(main())
