from coevo.studies.command import main

raise SystemExit(main())
