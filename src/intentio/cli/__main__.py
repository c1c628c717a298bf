from intentio.cli import app

app()
