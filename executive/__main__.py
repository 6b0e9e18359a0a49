from executive.cli import main

raise SystemExit(main())
