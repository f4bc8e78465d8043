"""The `mazelab` command line; each subcommand lives in its own module.

The only part of mazelab that parses arguments, prints or chooses an exit status: library code
raises `MazelabError`s and logs, and the CLI turns them into one line and exit 2.
"""
