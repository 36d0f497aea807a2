from kinlog.cli import main

raise SystemExit(main())
