; Inno Setup script of the standalone ykq build for Windows.
;   1. python installers\build.py            (makes dist\ykq\ykq.exe)
;   2. iscc installers\windows\ykq.iss       (makes dist\installer\ykq-<version>-setup.exe)
; Paths are relative to this script's folder (installers\windows). Override the version with
;   iscc /DAppVersion=0.2.0 installers\windows\ykq.iss

#ifndef AppVersion
  #define AppVersion "0.1.0"
#endif
#define AppName "ykq"
#define AppExe "ykq.exe"
#define DistDir "..\..\dist\ykq"

[Setup]
; AppId identifies the installation for upgrades and uninstall: never change it.
AppId={{6A0E3C52-7D1B-4F0A-9B6E-2C4D8E1F5A37}
AppName={#AppName}
AppVersion={#AppVersion}
AppVerName={#AppName} {#AppVersion}
AppPublisher=ykq developers
AppComments=Guiding force Y and Y/Q of a two-axle wagon in a curve
DefaultDirName={autopf}\{#AppName}
DefaultGroupName={#AppName}
DisableProgramGroupPage=yes
PrivilegesRequired=lowest
PrivilegesRequiredOverridesAllowed=dialog
ArchitecturesAllowed=x64compatible
ArchitecturesInstallIn64BitMode=x64compatible
OutputDir=..\..\dist\installer
OutputBaseFilename=ykq-{#AppVersion}-setup
SetupIconFile=..\..\resources\ykq.ico
UninstallDisplayIcon={app}\{#AppExe}
UninstallDisplayName={#AppName} {#AppVersion}
Compression=lzma2/max
SolidCompression=yes
WizardStyle=modern

[Languages]
Name: "english"; MessagesFile: "compiler:Default.isl"

[Tasks]
Name: "desktopicon"; Description: "{cm:CreateDesktopIcon}"; GroupDescription: "{cm:AdditionalIcons}"; Flags: unchecked

[Files]
Source: "{#DistDir}\*"; DestDir: "{app}"; Flags: ignoreversion recursesubdirs createallsubdirs
Source: "..\..\resources\ykq.ico"; DestDir: "{app}"; Flags: ignoreversion

[Icons]
Name: "{group}\{#AppName}"; Filename: "{app}\{#AppExe}"; IconFilename: "{app}\ykq.ico"
Name: "{group}\{cm:UninstallProgram,{#AppName}}"; Filename: "{uninstallexe}"
Name: "{autodesktop}\{#AppName}"; Filename: "{app}\{#AppExe}"; IconFilename: "{app}\ykq.ico"; Tasks: desktopicon

[Run]
Filename: "{app}\{#AppExe}"; Description: "{cm:LaunchProgram,{#AppName}}"; Flags: nowait postinstall skipifsilent

[UninstallDelete]
Type: filesandordirs; Name: "{app}"
