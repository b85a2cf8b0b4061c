# Tools: experiment runner, scenario runner.
