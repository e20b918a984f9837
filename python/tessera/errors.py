"""What the client raises: FarmError for a call the master refused or could not answer (its gRPC
status and the master's message, which names the offending field or limit) or for a missing
`tessera` binary, SceneError for a scene or scene file the renderer refuses here, before anything
is sent."""

import grpc


class FarmError(Exception):
    """A call that failed. `code` is the grpc.StatusCode, `call` the RPC's name and `details` the
    master's message as it sent it. Subclasses name the common codes so callers can catch, say,
    an AuthenticationError without comparing codes."""

    def __init__(self, call, code, details):
        super().__init__(f"{call}: {details} ({code.name})")
        self.call = call
        self.code = code
        self.details = details


class AuthenticationError(FarmError):
    """UNAUTHENTICATED: a missing or wrong client token."""


class PermissionDeniedError(FarmError):
    """PERMISSION_DENIED."""


class InvalidArgumentError(FarmError):
    """INVALID_ARGUMENT: the request (usually the job) was refused; the message names the field."""


class NotFoundError(FarmError):
    """NOT_FOUND: no such job (or output)."""


class FailedPreconditionError(FarmError):
    """FAILED_PRECONDITION: the job is not in a state that allows the action."""


class ResourceExhaustedError(FarmError):
    """RESOURCE_EXHAUSTED: over a size or count limit, which the message names."""


class UnavailableError(FarmError):
    """UNAVAILABLE: the master cannot be reached."""


class DeadlineExceededError(FarmError):
    """DEADLINE_EXCEEDED: no answer within the client's timeout."""


_BY_CODE = {
    grpc.StatusCode.UNAUTHENTICATED: AuthenticationError,
    grpc.StatusCode.PERMISSION_DENIED: PermissionDeniedError,
    grpc.StatusCode.INVALID_ARGUMENT: InvalidArgumentError,
    grpc.StatusCode.NOT_FOUND: NotFoundError,
    grpc.StatusCode.FAILED_PRECONDITION: FailedPreconditionError,
    grpc.StatusCode.RESOURCE_EXHAUSTED: ResourceExhaustedError,
    grpc.StatusCode.UNAVAILABLE: UnavailableError,
    grpc.StatusCode.DEADLINE_EXCEEDED: DeadlineExceededError,
}


def farm_error(call, code, details):
    """The FarmError subclass for `code`."""
    return _BY_CODE.get(code, FarmError)(call, code, details or "")


def from_rpc_error(call, error):
    """A grpc.RpcError (which is also a grpc.Call) as a FarmError."""
    return farm_error(call, error.code(), error.details())


class TesseraBinaryError(FarmError):
    """The `tessera` binary the client reads scenes with (tessera.scene_check) is missing, not
    executable, or printed what the client cannot read. `code` is None."""

    def __init__(self, details):
        Exception.__init__(self, details)
        self.call = "tessera scene-files"
        self.code = None
        self.details = details


class SceneError(ValueError):
    """A scene the renderer refuses: a file that cannot be read or parsed, a bad render flag, or a
    file it names that is missing or leaves the scene's directory. The message is the renderer's:
    it starts with the file (and line) or the scene field."""


class FetchError(RuntimeError):
    """A fetched file that did not match the master's content hash twice, or an output path that
    would leave the directory fetched into."""
